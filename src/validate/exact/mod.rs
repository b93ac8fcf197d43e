//! Exact and similarity solutions used as references.
