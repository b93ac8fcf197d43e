//! One snapshot frame of the particles, in id order, with the datasets the deck asks for.

use crate::io::snapshot::{FieldData, Frame};
use crate::material::strength::StrengthParams;
use crate::sph::Particles;

/// One snapshot of the particles, in id order. `rho0[k]` is the reference density of material
/// `k`, for the `fragment` dataset (friends-of-friends ids, [`crate::coupling::fragments`]),
/// which every snapshot holds whatever `fields` lists; `strength[k]` its strength constants
/// (empty without strength), for the `temperature` dataset.
pub fn frame<const D: usize>(
    p: &Particles<D>,
    time: f64,
    step: u64,
    fields: Option<&[String]>,
    rho0: &[f64],
    strength: &[Option<StrengthParams>],
) -> Frame {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| p.id[i]);
    let want = |name: &str| fields.is_none_or(|f| f.iter().any(|x| x == name));
    let mut out = particle_fields(p, &order, &want);
    out.extend(stress_fields(p, &order, &want));
    out.extend(heat_fields(p, &order, &want, strength));
    // Boundary particles (fixed: they move with a rigid body and stand for its matter) are
    // flagged, so that the debris report leaves their mass to the body.
    if p.fixed.iter().any(|&f| f) {
        let fixed = order.iter().map(|&i| u32::from(p.fixed[i])).collect();
        out.push(("fixed".into(), FieldData::U32(fixed)));
    }
    if let Some(label) = fragment_labels(p, &order, rho0) {
        out.push(("fragment".into(), FieldData::U32(label)));
    }
    Frame {
        time,
        step,
        fields: out,
    }
}

/// The datasets of every particle (`id`, `material`, kinematics, thermodynamic state, h) that
/// `want` selects, in `order`.
fn particle_fields<const D: usize>(
    p: &Particles<D>,
    order: &[usize],
    want: &dyn Fn(&str) -> bool,
) -> Vec<(String, FieldData)> {
    let scalar = |v: &[f64]| FieldData::scalar(order.iter().map(|&i| v[i]).collect());
    let vector = |v: &[crate::sph::Vector<D>]| FieldData::F64 {
        data: order
            .iter()
            .flat_map(|&i| v[i].iter().copied().collect::<Vec<_>>())
            .collect(),
        shape: vec![p.len(), D],
    };
    let mut out = Vec::new();
    if want("id") {
        out.push((
            "id".into(),
            FieldData::U64(order.iter().map(|&i| p.id[i]).collect()),
        ));
    }
    if want("material") {
        out.push((
            "material".into(),
            FieldData::U32(order.iter().map(|&i| p.material[i]).collect()),
        ));
    }
    let named: [(&str, &dyn Fn() -> FieldData); 7] = [
        ("position", &|| vector(&p.x)),
        ("velocity", &|| vector(&p.v)),
        ("mass", &|| scalar(&p.m)),
        ("density", &|| scalar(&p.rho)),
        ("pressure", &|| scalar(&p.p)),
        ("internal_energy", &|| scalar(&p.e)),
        ("smoothing_length", &|| scalar(&p.h)),
    ];
    for (name, make) in named {
        if want(name) {
            out.push((name.to_string(), make()));
        }
    }
    out
}

/// The strength datasets (deviatoric stress, its zz part in 2D, plastic strain, damage) that
/// `want` selects, in `order`; none without strength.
fn stress_fields<const D: usize>(
    p: &Particles<D>,
    order: &[usize],
    want: &dyn Fn(&str) -> bool,
) -> Vec<(String, FieldData)> {
    let mut out = Vec::new();
    let Some(st) = &p.stress else {
        return out;
    };
    let scalar = |v: &[f64]| FieldData::scalar(order.iter().map(|&i| v[i]).collect());
    if want("deviatoric_stress") {
        out.push((
            "deviatoric_stress".into(),
            FieldData::F64 {
                // Row-major D×D per particle.
                data: order
                    .iter()
                    .flat_map(|&i| {
                        let s = st.s[i];
                        (0..D).flat_map(move |r| (0..D).map(move |c| s[(r, c)]))
                    })
                    .collect(),
                shape: vec![p.len(), D, D],
            },
        ));
    }
    if D == 2 && want("deviatoric_stress_zz") {
        out.push((
            "deviatoric_stress_zz".into(),
            FieldData::scalar(
                order
                    .iter()
                    .map(|&i| crate::sph::stress::s_zz(&st.s[i]))
                    .collect(),
            ),
        ));
    }
    if want("plastic_strain") {
        out.push(("plastic_strain".into(), scalar(&st.eps_p)));
    }
    if want("damage") {
        out.push(("damage".into(), scalar(&st.damage)));
    }
    out
}

/// Where the heat goes, with strength only: `plastic_work` W_p (J/kg, the specific plastic work
/// Σ Y Δε_p/ρ of the radial return, [`crate::sph::stress`]) and `temperature` (K), the
/// temperature the Johnson–Cook softening reads ([`StrengthParams::temperature`]: T_room + e/c_p,
/// or T_room + β W_p/c_p with Taylor–Quinney heating); NaN where the particle's material has no
/// specific heat (a fluid, or strength without `specific_heat`).
fn heat_fields<const D: usize>(
    p: &Particles<D>,
    order: &[usize],
    want: &dyn Fn(&str) -> bool,
    strength: &[Option<StrengthParams>],
) -> Vec<(String, FieldData)> {
    let mut out = Vec::new();
    let Some(st) = &p.stress else {
        return out;
    };
    if want("plastic_work") {
        let wp = order.iter().map(|&i| st.plastic_work[i]).collect();
        out.push(("plastic_work".into(), FieldData::scalar(wp)));
    }
    if want("temperature") {
        let t = order
            .iter()
            .map(|&i| {
                strength
                    .get(p.material[i] as usize)
                    .and_then(|s| s.as_ref())
                    .and_then(|s| s.temperature(p.e[i], st.plastic_work[i]))
                    .unwrap_or(f64::NAN)
            })
            .collect();
        out.push(("temperature".into(), FieldData::scalar(t)));
    }
    out
}

/// Friends-of-friends fragment ids of the particles in `order`
/// ([`crate::coupling::find_fragments`], default options); None when they cannot be found.
fn fragment_labels<const D: usize>(
    p: &Particles<D>,
    order: &[usize],
    rho0: &[f64],
) -> Option<Vec<u32>> {
    let pick = |v: &[f64]| order.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let x: Vec<_> = order.iter().map(|&i| p.x[i]).collect();
    let mat_rho0: Vec<f64> = order
        .iter()
        .map(|&i| rho0.get(p.material[i] as usize).copied().unwrap_or(0.0))
        .collect();
    let opt = crate::coupling::FragmentOptions::default();
    let damage = p.stress.as_ref().map(|st| pick(&st.damage));
    let found = crate::coupling::find_fragments(
        &x,
        &pick(&p.m),
        &pick(&p.rho),
        &mat_rho0,
        damage.as_deref(),
        &opt,
    );
    found.ok().map(|f| f.label)
}
