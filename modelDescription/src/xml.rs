//! `modelDescription.xml` for FMI 2.0 co-simulation, written with quick-xml.
//!
//! Element order of `fmiModelDescription` is the FMI 2.0 XSD's sequence: CoSimulation,
//! UnitDefinitions, TypeDefinitions (none here), LogCategories, DefaultExperiment,
//! VendorAnnotations, ModelVariables, ModelStructure. ModelVariables are in value-reference
//! order; ModelStructure lists every output under `<Outputs>` and (all outputs are
//! `initial="calculated"`) under `<InitialUnknowns>`, with `dependencies` = the 1-based indices
//! of the inputs it feeds through from ([`VariableTable::dependencies`]) — `dependencies=""`
//! for `added_mass[r,c]` and `wave.elevation`.

use crate::guid::content_guid;

use crate::table::{Causality, ModelInfo, VariableTable};
use crate::units::UNITS;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

/// `modelIdentifier` of the co-simulation interface: the binary is
/// `binaries/<platform>/hydrofmu.so` and exports unprefixed `fmi2*` symbols.
pub const MODEL_IDENTIFIER: &str = "hydrofmu";

/// The log categories the binary understands (`fmi2SetDebugLogging`).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusError",
        "errors (always reported, whatever the debug-logging setting)",
    ),
    ("logStatusWarning", "warnings"),
    ("logCalls", "every fmi2 call with its arguments"),
    ("logAll", "everything"),
];

/// The FMU's description: table, GUID and the data the XML needs.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    /// The BEM file name and bodies the table was built from (model name and description).
    pub info: ModelInfo,
    /// The variable table for `info` (already [`VariableTable::check`]ed).
    pub table: VariableTable,
    /// The content GUID ([`content_guid`] of the table and the BEM file bytes), in the form
    /// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`; attribute `guid` of the root.
    pub guid: String,
}

impl ModelDescription {
    /// Builds the table for `info` and the content GUID from it and the BEM file bytes.
    pub fn new(info: ModelInfo, bem_bytes: &[u8]) -> Result<Self, String> {
        let table = VariableTable::new(&info)?;
        table.check()?;
        let guid = content_guid(&table, bem_bytes);
        Ok(ModelDescription { info, table, guid })
    }

    /// The XML text.
    pub fn to_xml(&self) -> String {
        model_description_xml(&self.table, &self.info, &self.guid)
    }
}

struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn start(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(name);
        for a in attrs {
            e.push_attribute(*a);
        }
        self.w
            .write_event(Event::Start(e))
            .expect("writing to a Vec cannot fail");
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(name);
        for a in attrs {
            e.push_attribute(*a);
        }
        self.w
            .write_event(Event::Empty(e))
            .expect("writing to a Vec cannot fail");
    }
    fn end(&mut self, name: &str) {
        self.w
            .write_event(Event::End(BytesEnd::new(name)))
            .expect("writing to a Vec cannot fail");
    }
}

fn fmt_f64(x: f64) -> String {
    format!("{x:?}")
}

/// Writes the XML for `table` (built from `info`) with GUID `guid`.
pub fn model_description_xml(table: &VariableTable, info: &ModelInfo, guid: &str) -> String {
    let mut x = Xml {
        w: Writer::new_with_indent(Vec::new(), b' ', 2),
    };
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .unwrap();
    write_root_start(&mut x, table, info, guid);
    write_co_simulation(&mut x);
    write_unit_definitions(&mut x);
    write_log_categories(&mut x);
    x.empty(
        "DefaultExperiment",
        &[("startTime", "0.0"), ("stepSize", "0.01")],
    );

    write_model_variables(&mut x, table);
    write_model_structure(&mut x, table);
    x.end("fmiModelDescription");
    let mut s = String::from_utf8(x.w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

/// The `fmiModelDescription` start tag: model name `hydrofmu_<BEM file stem>`, GUID,
/// description, version and generation tool (this crate's version), structured naming.
fn write_root_start(x: &mut Xml, table: &VariableTable, info: &ModelInfo, guid: &str) {
    let stem = info
        .bem_file
        .rsplit_once('.')
        .map(|(s, _)| s)
        .unwrap_or(&info.bem_file);
    let model_name = format!("hydrofmu_{stem}");
    let description = format!(
        "HydroFMU: linear potential-flow hydrodynamics of {} bod{} from {} (hydrostatics, \
         radiation convolution, wave excitation, added mass)",
        table.n_bodies,
        if table.n_bodies == 1 { "y" } else { "ies" },
        info.bem_file
    );
    let tool = format!("hydrofmu {}", env!("CARGO_PKG_VERSION"));
    x.start(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", &model_name),
            ("guid", guid),
            ("description", &description),
            ("version", env!("CARGO_PKG_VERSION")),
            ("generationTool", &tool),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ],
    );
}

/// The `CoSimulation` element: the capability flags of the binary.
fn write_co_simulation(x: &mut Xml) {
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "true"),
        ],
    );
}

/// `UnitDefinitions`: one `Unit` with its `BaseUnit` exponents per entry of [`UNITS`].
fn write_unit_definitions(x: &mut Xml) {
    x.start("UnitDefinitions", &[]);
    for u in UNITS {
        x.start("Unit", &[("name", u.name)]);
        let mut attrs: Vec<(&str, String)> = Vec::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                attrs.push((k, e.to_string()));
            }
        }
        if u.factor != 1.0 {
            attrs.push(("factor", fmt_f64(u.factor)));
        }
        let a: Vec<(&str, &str)> = attrs.iter().map(|(k, v)| (*k, v.as_str())).collect();
        x.empty("BaseUnit", &a);
        x.end("Unit");
    }
    x.end("UnitDefinitions");
}

/// `LogCategories`: [`LOG_CATEGORIES`].
fn write_log_categories(x: &mut Xml) {
    x.start("LogCategories", &[]);
    for (name, desc) in LOG_CATEGORIES {
        x.empty("Category", &[("name", name), ("description", desc)]);
    }
    x.end("LogCategories");
}

/// `ModelVariables`: one `ScalarVariable` per table entry, in value-reference order.
fn write_model_variables(x: &mut Xml, table: &VariableTable) {
    x.start("ModelVariables", &[]);
    for v in &table.variables {
        let vr = v.value_reference.to_string();
        let mut attrs: Vec<(&str, &str)> = vec![
            ("name", &v.name),
            ("valueReference", &vr),
            ("description", &v.description),
            ("causality", v.causality.as_str()),
            ("variability", v.variability.as_str()),
        ];
        if let Some(i) = v.initial {
            attrs.push(("initial", i.as_str()));
        }
        x.start("ScalarVariable", &attrs);
        let start = v.start.as_ref().map(|s| s.to_xml());
        let min = v.min.map(fmt_f64_typed(v.scalar_type));
        let max = v.max.map(fmt_f64_typed(v.scalar_type));
        let mut ta: Vec<(&str, &str)> = Vec::new();
        if let Some(u) = v.unit {
            ta.push(("unit", u));
        }
        if let Some(m) = &min {
            ta.push(("min", m));
        }
        if let Some(m) = &max {
            ta.push(("max", m));
        }
        if let Some(s) = &start {
            ta.push(("start", s));
        }
        x.empty(v.scalar_type.xml_name(), &ta);
        x.end("ScalarVariable");
    }
    x.end("ModelVariables");
}

/// `ModelStructure`: every output under `Outputs` and `InitialUnknowns`, with the 1-based
/// indices of the inputs it depends on.
fn write_model_structure(x: &mut Xml, table: &VariableTable) {
    x.start("ModelStructure", &[]);
    for section in ["Outputs", "InitialUnknowns"] {
        x.start(section, &[]);
        for (i, v) in table.variables.iter().enumerate() {
            if v.causality != Causality::Output {
                continue;
            }
            let deps: Vec<String> = table
                .dependencies(v.id)
                .into_iter()
                .map(|d| table.index_of(d).expect("dependency in table").to_string())
                .collect();
            let index = (i + 1).to_string();
            let deps = deps.join(" ");
            x.empty("Unknown", &[("index", &index), ("dependencies", &deps)]);
        }
        x.end(section);
    }
    x.end("ModelStructure");
}

fn fmt_f64_typed(t: crate::table::ScalarType) -> impl Fn(f64) -> String {
    move |v| match t {
        crate::table::ScalarType::Integer => format!("{}", v as i64),
        _ => fmt_f64(v),
    }
}

/// Convenience: the XML and GUID for `info` and the file bytes.
pub fn build(info: ModelInfo, bem_bytes: &[u8]) -> Result<(String, String), String> {
    let md = ModelDescription::new(info, bem_bytes)?;
    let xml = md.to_xml();
    Ok((xml, md.guid))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::BodyInfo;
    use quick_xml::events::Event;
    use quick_xml::Reader;

    fn info(n: usize) -> ModelInfo {
        ModelInfo {
            bem_file: "two & <bodies>.h5".into(),
            bodies: (0..n)
                .map(|b| BodyInfo {
                    name: format!("b\"{b}"),
                    cg: [0.0, 5.0 * b as f64, -2.0],
                })
                .collect(),
        }
    }

    /// What [`test_xml_structure_and_order`] reads from the XML.
    struct Parsed {
        /// Open elements left at the end (empty for well-formed XML).
        stack: Vec<String>,
        /// The children of the root element, in order.
        top: Vec<String>,
        /// `(name, valueReference)` of every ScalarVariable, in order.
        vars: Vec<(String, u32)>,
        /// `(index, dependencies)` of every Unknown, by section (Outputs, InitialUnknowns).
        unknowns: Unknowns,
        /// The attributes of the root element.
        attrs_of_root: Vec<(String, String)>,
    }

    type Unknowns = std::collections::HashMap<String, Vec<(usize, String)>>;

    /// Reads `xml` event by event (panics if it is not well formed).
    fn parse(xml: &str) -> Parsed {
        let mut r = Reader::from_str(xml);
        r.config_mut().check_end_names = true;
        let mut stack: Vec<String> = Vec::new();
        let mut top = Vec::new();
        let mut vars = Vec::new();
        let mut unknowns: std::collections::HashMap<String, Vec<(usize, String)>> =
            Default::default();
        let mut attrs_of_root = Vec::new();
        loop {
            let ev = r.read_event().expect("well-formed XML");
            let (e, empty) = match &ev {
                Event::Start(e) => (e.clone(), false),
                Event::Empty(e) => (e.clone(), true),
                Event::End(_) => {
                    stack.pop();
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = e.name().as_ref().to_string();
            let attrs: Vec<(String, String)> = e
                .attributes()
                .map(|a| {
                    let a = a.unwrap();
                    (
                        a.key.as_ref().to_string(),
                        a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .unwrap()
                            .to_string(),
                    )
                })
                .collect();
            let get = |k: &str| attrs.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
            if stack.is_empty() {
                attrs_of_root = attrs.clone();
            }
            if stack.len() == 1 {
                top.push(name.clone());
            }
            if name == "ScalarVariable" {
                vars.push((
                    get("name").unwrap(),
                    get("valueReference").unwrap().parse::<u32>().unwrap(),
                ));
            }
            if name == "Unknown" {
                let sec = stack.last().unwrap().clone();
                unknowns.entry(sec).or_default().push((
                    get("index").unwrap().parse().unwrap(),
                    get("dependencies").unwrap(),
                ));
            }
            if !empty {
                stack.push(name);
            }
        }
        Parsed {
            stack,
            top,
            vars,
            unknowns,
            attrs_of_root,
        }
    }

    /// Every output is in both sections, with `dependencies=""` for added mass and the wave
    /// elevation and only inputs in the others' dependencies.
    fn check_unknowns(md: &ModelDescription, unknowns: &Unknowns) {
        let n_out = md
            .table
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        for sec in ["Outputs", "InitialUnknowns"] {
            let u = &unknowns[sec];
            assert_eq!(u.len(), n_out);
            for (idx, deps) in u {
                let v = &md.table.variables[idx - 1];
                assert_eq!(v.causality, Causality::Output);
                if v.name.starts_with("added_mass") || v.name == "wave.elevation" {
                    assert_eq!(deps, "", "{}", v.name);
                } else {
                    assert!(!deps.is_empty(), "{}", v.name);
                    for d in deps.split(' ') {
                        let dv = &md.table.variables[d.parse::<usize>().unwrap() - 1];
                        assert_eq!(
                            dv.causality,
                            Causality::Input,
                            "{} depends on {}",
                            v.name,
                            dv.name
                        );
                    }
                }
            }
        }
    }

    /// Well-formed XML; top-level element order per the FMI 2.0 XSD; one ScalarVariable per
    /// table entry in value-reference order; every output in Outputs and InitialUnknowns;
    /// `dependencies=""` for added mass; special characters escaped.
    #[test]
    fn test_xml_structure_and_order() {
        for n in [1usize, 2] {
            let md = ModelDescription::new(info(n), b"bytes").unwrap();
            let xml = md.to_xml();
            let Parsed {
                stack,
                top,
                vars,
                unknowns,
                attrs_of_root,
            } = parse(&xml);
            assert!(stack.is_empty());
            assert_eq!(
                top,
                [
                    "CoSimulation",
                    "UnitDefinitions",
                    "LogCategories",
                    "DefaultExperiment",
                    "ModelVariables",
                    "ModelStructure"
                ]
            );
            let root = |k: &str| {
                attrs_of_root
                    .iter()
                    .find(|(a, _)| a == k)
                    .map(|(_, v)| v.clone())
                    .unwrap()
            };
            assert_eq!(root("fmiVersion"), "2.0");
            assert_eq!(root("variableNamingConvention"), "structured");
            assert_eq!(root("guid"), md.guid);
            assert!(
                root("description").contains("two & <bodies>.h5"),
                "escaping round-trips"
            );
            assert_eq!(vars.len(), md.table.variables.len());
            assert!(
                vars.windows(2).all(|w| w[0].1 < w[1].1),
                "value-reference order"
            );
            check_unknowns(&md, &unknowns);
            assert!(xml.contains(r#"dependencies="""#));
            for flag in [
                "canHandleVariableCommunicationStepSize=\"true\"",
                "canGetAndSetFMUstate=\"true\"",
                "canSerializeFMUstate=\"true\"",
                "providesDirectionalDerivative=\"true\"",
                "canNotUseMemoryManagementFunctions=\"true\"",
                "needsExecutionTool=\"false\"",
                "canBeInstantiatedOnlyOncePerProcess=\"false\"",
            ] {
                assert!(xml.contains(flag), "{flag}");
            }
        }
    }
}
