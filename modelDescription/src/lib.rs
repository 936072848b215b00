//! The FMU variable table of HydroFMU (names, value references, causality) and the generation of
//! `modelDescription.xml`. Both the FMU binary (`hydrofmu::fmi2`) and the packager
//! (`hydrofmu fmu`) use this crate, so the XML and the binary cannot disagree.
//!
//! - [`table`]: THE variable table for N bodies ([`VariableTable`]), the typed variable ids
//!   ([`VarId`]) and the value-reference layout (a pure function of the id and N).
//! - [`units`]: the `UnitDefinitions` (SI base-unit exponents).
//! - [`guid`]: the content GUID, a 128-bit FNV-1a hash of the table and the BEM file bytes.
//! - [`xml`]: `modelDescription.xml` (FMI 2.0 co-simulation) written with quick-xml, in the
//!   element order of the FMI 2.0 XSD.
//! - [`naming`]: the `structured` variable-name grammar (a checker, for tests and tools).
//!
//! The contract is docs/contracts.md, "FMU contract": names are an interface — extend, never
//! rename.

pub mod guid;
pub mod naming;
pub mod table;
pub mod units;
pub mod xml;

pub use guid::{content_guid, Fnv128};
pub use table::{
    BodyGroup, BodyInfo, Causality, Initial, ModelInfo, Param, ScalarType, Start, VarId,
    Variability, Variable, VariableTable, MAX_BODIES,
};
pub use xml::{model_description_xml, ModelDescription, MODEL_IDENTIFIER};

/// Number of degrees of freedom per body: surge, sway, heave, roll, pitch, yaw.
pub const DOF_PER_BODY: usize = 6;

/// Global dof index (0-based) of `dof` (0-based, 0..6) of body `body` (0-based):
/// `6·body + dof` — the convention of docs/architecture.md written 0-based.
pub const fn global_dof(body: usize, dof: usize) -> usize {
    DOF_PER_BODY * body + dof
}

/// Names of the six rigid-body dof in file order.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn test_naming_global_dof() {
        assert_eq!(global_dof(0, 2), 2);
        assert_eq!(global_dof(2, 4), 16);
    }
}
