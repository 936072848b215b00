//! The `UnitDefinitions` of the FMU: every unit a variable uses, with its SI base-unit exponents
//! (FMI 2.0 `BaseUnit`: value_SI = factor · value + offset).

/// One unit: its name (as written in `unit="..."`), the exponents of the SI base units
/// kg, m, s and rad, and the factor to SI (1 except for `deg`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    /// The unit name, written in the `unit` attribute of a variable and as `<Unit name>`
    /// (FMI's ASCII spelling: `N.m`, `m/s2`, `kg.m2`).
    pub name: &'static str,
    /// Exponent of kg (`BaseUnit kg`; omitted from the XML when 0).
    pub kg: i32,
    /// Exponent of m (`BaseUnit m`; omitted when 0).
    pub m: i32,
    /// Exponent of s (`BaseUnit s`; omitted when 0).
    pub s: i32,
    /// Exponent of rad (`BaseUnit rad`; omitted when 0).
    pub rad: i32,
    /// `BaseUnit factor`: value in SI = factor · value (offset always 0). 1 (omitted from the
    /// XML) except π/180 for `deg`.
    pub factor: f64,
}

const fn u(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad,
        factor: 1.0,
    }
}

/// All units, in the order they are written. `rad` is an FMI base unit of its own (so angles and
/// lengths stay distinguishable); `deg` = (π/180) rad is used only by `wave.direction`.
pub const UNITS: &[UnitDef] = &[
    u("m", 0, 1, 0, 0),
    u("rad", 0, 0, 0, 1),
    u("m/s", 0, 1, -1, 0),
    u("rad/s", 0, 0, -1, 1),
    u("m/s2", 0, 1, -2, 0),
    u("rad/s2", 0, 0, -2, 1),
    u("N", 1, 1, -2, 0),
    u("N.m", 1, 2, -2, 0),
    u("kg", 1, 0, 0, 0),
    u("kg.m", 1, 1, 0, 0),
    u("kg.m2", 1, 2, 0, 0),
    u("s", 0, 0, 1, 0),
    u("N.s2/m2", 1, -1, 0, 0),
    u("N.s2/rad2", 1, 1, 0, -2),
    u("N.m.s2/m2", 1, 0, 0, 0),
    u("N.m.s2/rad2", 1, 2, 0, -2),
    UnitDef {
        name: "deg",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
        factor: std::f64::consts::PI / 180.0,
    },
];

/// The unit definition called `name`.
pub fn unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|d| d.name == name)
}

/// Unit of a body kinematic/force quantity for dof `k` (0-based): the translational unit for
/// k < 3, the rotational one for k ≥ 3.
pub fn dof_unit(k: usize, translational: &'static str, rotational: &'static str) -> &'static str {
    if k < 3 {
        translational
    } else {
        rotational
    }
}

/// Unit of A∞[r, c] (0-based global dof): kg (force per translational acceleration), kg·m
/// (moment per translational, or force per angular acceleration), kg·m² (moment per angular).
pub fn added_mass_unit(r: usize, c: usize) -> &'static str {
    match (r % 6 >= 3) as u8 + (c % 6 >= 3) as u8 {
        0 => "kg",
        1 => "kg.m",
        _ => "kg.m2",
    }
}

/// Unit of the quadratic drag entry B[r, c] (0-based, within a body): force or moment (row)
/// per squared linear or angular velocity (column).
pub fn quadratic_drag_unit(r: usize, c: usize) -> &'static str {
    match (r >= 3, c >= 3) {
        (false, false) => "N.s2/m2",
        (false, true) => "N.s2/rad2",
        (true, false) => "N.m.s2/m2",
        (true, true) => "N.m.s2/rad2",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// N = kg·m/s², N·m = kg·m²/s², deg = π/180 rad; names unique.
    #[test]
    fn test_units_base_exponents() {
        let n = unit("N").unwrap();
        assert_eq!((n.kg, n.m, n.s, n.rad), (1, 1, -2, 0));
        let nm = unit("N.m").unwrap();
        assert_eq!((nm.kg, nm.m, nm.s), (1, 2, -2));
        assert!((unit("deg").unwrap().factor * 180.0 - std::f64::consts::PI).abs() < 1e-15);
        let mut names: Vec<_> = UNITS.iter().map(|u| u.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), UNITS.len());
        assert_eq!(added_mass_unit(2, 2), "kg");
        assert_eq!(added_mass_unit(2, 4), "kg.m");
        assert_eq!(added_mass_unit(10, 4), "kg.m2");
        assert_eq!(added_mass_unit(6, 0), "kg");
    }
}
