//! A blade's distributed structural properties (the project's CSV, `#` comments allowed):
//! a header `span_m,mass_per_length,EA,EI_flap,EI_edge,GJ,torsional_inertia,structural_twist_deg`
//! and one row per station — span from the root along the blade's (pitch) axis, ρA (kg/m), EA
//! (N), the principal bending stiffnesses against flapwise and edgewise deflection (N·m²), GJ
//! (N·m²), ρI_p (kg·m) and the structural twist θ_s of the principal axes (degrees, as the
//! aerodynamic twist: toward feather). Linear between stations.
//!
//! A beam section of the blade ([`BladeStructure::section`]) in a frame with local y along the
//! flapwise direction at zero pitch and twist (the rotor's downwind axis) and local z = x × y
//! (x root to tip): the principal flapwise direction is y turned by ψ = −(θ_s + β) about x
//! (β the blade's pitch at the reference), so with F = EI_flap, G = EI_edge
//!
//!   EI_z = F cos²ψ + G sin²ψ,  EI_y = F sin²ψ + G cos²ψ,  EI_yz = (F − G) sin ψ cos ψ
//!
//! ([`super::corotational_beam`]: EI_z resists deflection along y). The elastic and mass centres
//! are taken on the pitch axis (ElastoDyn's model; BeamDyn's offsets are left out).

use super::corotational_beam::BeamSection;
use std::path::Path;

/// One station (module docs); angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StructureStation {
    /// Span from the root along the pitch axis (m), column `span_m`.
    pub span: f64,
    /// ρA (kg/m), column `mass_per_length`.
    pub mass_per_length: f64,
    /// EA (N), column `EA`.
    pub ea: f64,
    /// Principal bending stiffness against flapwise deflection (N·m²), column `EI_flap`.
    pub ei_flap: f64,
    /// Principal bending stiffness against edgewise deflection (N·m²), column `EI_edge`.
    pub ei_edge: f64,
    /// Torsional stiffness GJ (N·m²), column `GJ`.
    pub gj: f64,
    /// ρI_p (kg·m), column `torsional_inertia`.
    pub torsional_inertia: f64,
    /// Structural twist θ_s of the principal axes (rad, toward feather; the file gives degrees
    /// in `structural_twist_deg`).
    pub twist: f64,
}

/// A blade's structure (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct BladeStructure {
    /// The stations, by strictly increasing span from 0 (the file's rows in order).
    pub stations: Vec<StructureStation>,
}

const HEADER: &str =
    "span_m,mass_per_length,EA,EI_flap,EI_edge,GJ,torsional_inertia,structural_twist_deg";

impl BladeStructure {
    /// Reads the file (module docs), checked against the blade length `length` (m): spans from
    /// 0, strictly increasing, within the blade; every property finite and > 0 (the twist
    /// finite). Errors name the file and the line.
    pub fn read(path: &Path, length: f64) -> Result<BladeStructure, String> {
        let names: Vec<&str> = HEADER.split(',').collect();
        let mut stations: Vec<StructureStation> = Vec::new();
        for (l, f) in crate::aero::blade_file::rows(path, HEADER)? {
            if f.len() != names.len() {
                return Err(format!(
                    "{}:{l}: {} fields: expected {}",
                    path.display(),
                    f.len(),
                    names.join(", ")
                ));
            }
            let mut v = [0.0; 8];
            for k in 0..8 {
                v[k] = f[k]
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "{}:{l}: {} = {:?} is not a finite number",
                            path.display(),
                            names[k],
                            f[k]
                        )
                    })?;
                if (1..7).contains(&k) && !(v[k] > 0.0) {
                    return Err(format!(
                        "{}:{l}: {} = {} must be > 0",
                        path.display(),
                        names[k],
                        v[k]
                    ));
                }
            }
            if !(0.0..=length * (1.0 + 1e-9)).contains(&v[0]) {
                return Err(format!(
                    "{}:{l}: span_m = {} is outside the blade (0 to tip radius − hub radius = \
                     {length} m)",
                    path.display(),
                    v[0]
                ));
            }
            match stations.last() {
                Some(p) if !(v[0] > p.span) => {
                    return Err(format!(
                        "{}:{l}: span_m = {} must be above the previous station's {}",
                        path.display(),
                        v[0],
                        p.span
                    ))
                }
                None if v[0] != 0.0 => {
                    return Err(format!(
                        "{}:{l}: the first station's span_m = {} must be 0 (the blade root)",
                        path.display(),
                        v[0]
                    ))
                }
                _ => {}
            }
            stations.push(StructureStation {
                span: v[0],
                mass_per_length: v[1],
                ea: v[2],
                ei_flap: v[3],
                ei_edge: v[4],
                gj: v[5],
                torsional_inertia: v[6],
                twist: v[7].to_radians(),
            });
        }
        if stations.len() < 2 {
            return Err(format!(
                "{}: {} station(s): a blade needs at least two",
                path.display(),
                stations.len()
            ));
        }
        Ok(BladeStructure { stations })
    }

    /// The properties at span `s` (m), linear between stations, held beyond the last.
    pub fn at(&self, s: f64) -> StructureStation {
        let st = &self.stations;
        let k = st.partition_point(|x| x.span <= s).clamp(1, st.len() - 1);
        let (a, b) = (&st[k - 1], &st[k]);
        let f = ((s - a.span) / (b.span - a.span)).clamp(0.0, 1.0);
        let l = |x: f64, y: f64| x + f * (y - x);
        StructureStation {
            span: s,
            mass_per_length: l(a.mass_per_length, b.mass_per_length),
            ea: l(a.ea, b.ea),
            ei_flap: l(a.ei_flap, b.ei_flap),
            ei_edge: l(a.ei_edge, b.ei_edge),
            gj: l(a.gj, b.gj),
            torsional_inertia: l(a.torsional_inertia, b.torsional_inertia),
            twist: l(a.twist, b.twist),
        }
    }

    /// The properties averaged over the spans [s0, s1] (m): the stations are linear between
    /// their spans, so the composite Simpson rule on 16 panels integrates them to the kinks'
    /// resolution. An element's section from its average keeps the element's mass exact and its
    /// stiffness where it varies fast (a blade's root), unlike the mid-span values.
    pub fn average(&self, s0: f64, s1: f64) -> StructureStation {
        let n = 16;
        let mut acc = [0.0; 7];
        for i in 0..=n {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let st = self.at(s0 + (s1 - s0) * i as f64 / n as f64);
            for (a, v) in acc.iter_mut().zip([
                st.mass_per_length,
                st.ea,
                st.ei_flap,
                st.ei_edge,
                st.gj,
                st.torsional_inertia,
                st.twist,
            ]) {
                *a += w * v / (3.0 * n as f64);
            }
        }
        StructureStation {
            span: 0.5 * (s0 + s1),
            mass_per_length: acc[0],
            ea: acc[1],
            ei_flap: acc[2],
            ei_edge: acc[3],
            gj: acc[4],
            torsional_inertia: acc[5],
            twist: acc[6],
        }
    }

    /// The beam section of the element over the spans [s0, s1] (m; [`BladeStructure::average`])
    /// for the blade at pitch `pitch` (rad), with stiffness-proportional damping β.
    pub fn element_section(&self, s0: f64, s1: f64, pitch: f64, damping: f64) -> BeamSection {
        Self::beam_section(&self.average(s0, s1), pitch, damping)
    }

    /// The beam section at span `s` (m) for the blade at pitch `pitch` (rad), with stiffness-
    /// proportional damping β (module docs).
    pub fn section(&self, s: f64, pitch: f64, damping: f64) -> BeamSection {
        Self::beam_section(&self.at(s), pitch, damping)
    }

    fn beam_section(st: &StructureStation, pitch: f64, damping: f64) -> BeamSection {
        let (sp, cp) = (-(st.twist + pitch)).sin_cos();
        let (f, g) = (st.ei_flap, st.ei_edge);
        BeamSection {
            mass_per_length: st.mass_per_length,
            torsional_inertia: st.torsional_inertia,
            ea: st.ea,
            eiy: f * sp * sp + g * cp * cp,
            eiz: f * cp * cp + g * sp * sp,
            gj: st.gj,
            damping,
            elastic_center: [0.0; 2],
            mass_center: [0.0; 2],
            eiyz: (f - g) * sp * cp,
        }
    }

    /// ∫ρA ds, ∫ρA s ds, ∫ρA s² ds over the blade (trapezoidal on the stations), with s from the
    /// root plus `offset` (the hub radius: moments about the rotor apex along the blade axis).
    pub fn mass_moments(&self, offset: f64) -> (f64, f64, f64) {
        let (mut m, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for w in self.stations.windows(2) {
            let ds = w[1].span - w[0].span;
            for st in w {
                let r = offset + st.span;
                m += 0.5 * ds * st.mass_per_length;
                s1 += 0.5 * ds * st.mass_per_length * r;
                s2 += 0.5 * ds * st.mass_per_length * r * r;
            }
        }
        (m, s1, s2)
    }
}
