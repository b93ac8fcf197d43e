//! What limited a step, typed: the SPH criteria of [`crate::sph::timestep`] and the criteria of
//! a rigid-only step (no active SPH particle, [`crate::coupling::rigid_side`], **Event-driven
//! time**). `summary.json`'s `dt_limiter_counts` counts both by [`Limiter::name`].

use crate::sph::timestep::Criterion;

/// Serde of a field-less enum by its `name()` (a string in JSON and postcard alike, so that the
/// bytes are those of the string the field used to be), parsed back through `ALL`; `Display`
/// writes the name.
macro_rules! serde_by_name {
    ($t:ty, $what:literal) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let name = <String as serde::Deserialize>::deserialize(d)?;
                <$t>::ALL
                    .into_iter()
                    .find(|k| k.name() == name)
                    .ok_or_else(|| {
                        serde::de::Error::custom(format!(
                            concat!("`{}` is not ", $what, " (expected one of {})"),
                            name,
                            <$t>::ALL.map(|k| k.name()).join(", ")
                        ))
                    })
            }
        }
    };
}
pub(crate) use serde_by_name;

/// What limited a rigid-only step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RigidCriterion {
    /// Shortened to land on an output or the end time.
    Output,
    /// 3D: a body's rotation ω dt reached `max_rotation`.
    Rotation,
    /// A body's extremities swing ω R dt reached its particles' h.
    Swing,
    /// The earliest predicted fast meeting of a frozen fragment, less its guard (it wakes
    /// there).
    NextWake,
    /// A predicted contact below the wake speed, stepped onto in short steps for rapier.
    SlowContact,
}

impl RigidCriterion {
    /// Every criterion.
    pub const ALL: [RigidCriterion; 5] = [
        RigidCriterion::Output,
        RigidCriterion::Rotation,
        RigidCriterion::Swing,
        RigidCriterion::NextWake,
        RigidCriterion::SlowContact,
    ];

    /// Lower-case name, as in `summary.json` (prefixed `rigid_`, apart from the SPH criteria).
    pub fn name(self) -> &'static str {
        match self {
            RigidCriterion::Output => "rigid_output",
            RigidCriterion::Rotation => "rigid_rotation",
            RigidCriterion::Swing => "rigid_swing",
            RigidCriterion::NextWake => "rigid_next_wake",
            RigidCriterion::SlowContact => "rigid_slow_contact",
        }
    }
}

serde_by_name!(RigidCriterion, "a rigid-only step criterion");

/// What limited a step of either kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Limiter {
    /// An SPH step.
    Sph(Criterion),
    /// A rigid-only step.
    Rigid(RigidCriterion),
}

impl Limiter {
    /// Every limiter, SPH criteria first.
    pub const ALL: [Limiter; 10] = [
        Limiter::Sph(Criterion::Cfl),
        Limiter::Sph(Criterion::Viscosity),
        Limiter::Sph(Criterion::Acceleration),
        Limiter::Sph(Criterion::Growth),
        Limiter::Sph(Criterion::Output),
        Limiter::Rigid(RigidCriterion::Output),
        Limiter::Rigid(RigidCriterion::Rotation),
        Limiter::Rigid(RigidCriterion::Swing),
        Limiter::Rigid(RigidCriterion::NextWake),
        Limiter::Rigid(RigidCriterion::SlowContact),
    ];

    /// Lower-case name, as in `summary.json` and `series.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Limiter::Sph(c) => c.name(),
            Limiter::Rigid(c) => c.name(),
        }
    }
}

serde_by_name!(Limiter, "a time-step limiter");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limiters_round_trip_by_name_in_json_and_postcard() {
        for l in Limiter::ALL {
            let json = serde_json::to_string(&l).unwrap();
            assert_eq!(json, format!("\"{}\"", l.name()));
            assert_eq!(serde_json::from_str::<Limiter>(&json).unwrap(), l);
            let bytes = postcard::to_allocvec(&l).unwrap();
            assert_eq!(bytes, postcard::to_allocvec(l.name()).unwrap());
            assert_eq!(postcard::from_bytes::<Limiter>(&bytes).unwrap(), l);
        }
        let names: std::collections::BTreeSet<_> = Limiter::ALL.map(Limiter::name).into();
        assert_eq!(names.len(), Limiter::ALL.len(), "names are distinct");
        assert!(serde_json::from_str::<Limiter>("\"warp\"").is_err());
    }
}
