//! [`CouplingError`]: why the rigid side of a run cannot be saved into a checkpoint or put back
//! from one.

use crate::rigid::RigidError;

/// Why the rigid side (rapier world, satellite components, frozen store) cannot be saved or
/// restored.
#[derive(Debug, thiserror::Error)]
pub enum CouplingError {
    /// The rapier world cannot be saved or read back.
    #[error(transparent)]
    Rigid(#[from] RigidError),
    /// The handover's state cannot be encoded (postcard).
    #[error("handover state cannot be saved: {0}")]
    Encode(postcard::Error),
    /// The checkpoint's handover state cannot be decoded (postcard).
    #[error("handover state unreadable: {0}")]
    Decode(postcard::Error),
    /// The checkpoint holds a coupling state without a rigid world, or the reverse.
    #[error("the checkpoint's coupling state and rigid world do not match")]
    Mismatch,
    /// The checkpoint's satellite has another number of components than the deck's.
    #[error("the checkpoint has {checkpoint} satellite components, the deck {deck}")]
    Components {
        /// Components in the checkpoint.
        checkpoint: usize,
        /// Components in the deck's satellite.
        deck: usize,
    },
}
