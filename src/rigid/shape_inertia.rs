//! Mass and principal moments of inertia (about the centroid, in the shape's own axes) of the
//! shapes a satellite is built from: solid boxes, cylinders and spheres, and their hollow
//! (shell) versions with an optional fill. Cylinders run along z (URDF convention).
//!
//! Hollow shapes are the outer solid minus the inner solid (exact for any wall thickness, not
//! the thin-shell limit); a filled shape adds the inner solid at the fill density. Formulas:
//! box m(b²+c²)/12 …; cylinder Izz = mr²/2, Ixx = m(3r² + L²)/12; sphere 2mr²/5.

use std::f64::consts::PI;

/// Mass (kg) and principal moments (kg m², x, y, z) of one shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments about the centroid along the shape's x, y, z axes, kg m².
    pub moments: [f64; 3],
}

impl MassInertia {
    /// Sum of two shapes sharing a centroid and axes.
    pub fn plus(self, o: MassInertia) -> MassInertia {
        MassInertia {
            mass: self.mass + o.mass,
            moments: [0, 1, 2].map(|k| self.moments[k] + o.moments[k]),
        }
    }

    /// Difference (outer solid minus inner solid of the same density).
    fn minus(self, o: MassInertia) -> MassInertia {
        MassInertia {
            mass: self.mass - o.mass,
            moments: [0, 1, 2].map(|k| self.moments[k] - o.moments[k]),
        }
    }
}

/// The geometry of a shape (full side lengths; cylinders along z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solid {
    /// Box with full side lengths, m.
    Box([f64; 3]),
    /// Cylinder of radius and length (along z), m.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// Sphere of radius, m.
    Sphere(f64),
}

impl Solid {
    /// Volume, m³.
    pub fn volume(&self) -> f64 {
        match *self {
            Solid::Box([a, b, c]) => a * b * c,
            Solid::Cylinder { radius, length } => PI * radius * radius * length,
            Solid::Sphere(r) => 4.0 / 3.0 * PI * r.powi(3),
        }
    }

    /// The uniform solid of mass `m`.
    pub fn uniform(&self, m: f64) -> MassInertia {
        let moments = match *self {
            Solid::Box([a, b, c]) => [
                m * (b * b + c * c) / 12.0,
                m * (a * a + c * c) / 12.0,
                m * (a * a + b * b) / 12.0,
            ],
            Solid::Cylinder {
                radius: r,
                length: l,
            } => {
                let t = m * (3.0 * r * r + l * l) / 12.0;
                [t, t, m * r * r / 2.0]
            }
            Solid::Sphere(r) => [2.0 / 5.0 * m * r * r; 3],
        };
        MassInertia { mass: m, moments }
    }

    /// The uniform solid of density `rho`, kg/m³.
    pub fn of_density(&self, rho: f64) -> MassInertia {
        self.uniform(rho * self.volume())
    }

    /// The solid shrunk inwards by a wall `t`: a box loses t on each face, a sphere t of radius,
    /// a cylinder t of radius (an open tube: its ends are not walls). `None` if nothing is left.
    pub fn inner(&self, t: f64) -> Option<Solid> {
        let s = match *self {
            Solid::Box([a, b, c]) => Solid::Box([a - 2.0 * t, b - 2.0 * t, c - 2.0 * t]),
            Solid::Cylinder { radius, length } => Solid::Cylinder {
                radius: radius - t,
                length,
            },
            Solid::Sphere(r) => Solid::Sphere(r - t),
        };
        let ok = match s {
            Solid::Box(d) => d.iter().all(|&x| x > 0.0),
            Solid::Cylinder { radius, .. } => radius > 0.0,
            Solid::Sphere(r) => r > 0.0,
        };
        ok.then_some(s)
    }

    /// A hollow shape of wall `t` at density `rho_wall`, filled at `rho_fill` (0 for empty).
    pub fn shell(&self, t: f64, rho_wall: f64, rho_fill: f64) -> Option<MassInertia> {
        let inner = self.inner(t)?;
        let wall = self.of_density(rho_wall).minus(inner.of_density(rho_wall));
        Some(wall.plus(inner.of_density(rho_fill)))
    }
}
