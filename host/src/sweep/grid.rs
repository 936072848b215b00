//! The grid of a parameter sweep: `--vary KEY=SPEC` axes and their product, applied to a case
//! file's text.
//!
//! KEY is a dotted path into the case file: tables by name, arrays of tables by 0-based index
//! (`waves.period`, `ptos.0.damping`, `bodies.1.mass`). SPEC is a range `start:stop:step`
//! (start, start + step, … up to stop inclusive within 1e-9 of a step; each value computed as
//! start + k·step, never accumulated) or a comma list (`1e5,2e5`, `"JONSWAP","PM"`, `true`).
//! A value takes the TOML type of its text (integer, float, boolean, else string); where the case
//! already holds a float, an integer is written as that float. The varied case is then parsed by
//! the case parser, so an unknown key or a value of the wrong type is refused with its message.

/// One axis of the grid: a case-file key and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The dotted key (module docs).
    pub key: String,
    /// The values, in order.
    pub values: Vec<toml::Value>,
}

/// Largest number of values of one range axis.
pub const MAX_AXIS_VALUES: usize = 1_000_000;

/// One token of a list as a TOML value: integer, float, boolean, a quoted or bare string.
fn token(s: &str) -> toml::Value {
    let s = s.trim();
    if let Ok(i) = s.parse::<i64>() {
        return toml::Value::Integer(i);
    }
    if let Ok(x) = s.parse::<f64>() {
        return toml::Value::Float(x);
    }
    match s {
        "true" => toml::Value::Boolean(true),
        "false" => toml::Value::Boolean(false),
        _ => toml::Value::String(s.trim_matches('"').to_string()),
    }
}

/// Parses `--vary KEY=SPEC` (module docs).
pub fn parse_vary(arg: &str) -> Result<Axis, String> {
    let (key, spec) = arg
        .split_once('=')
        .ok_or_else(|| format!("--vary {arg:?}: expected KEY=start:stop:step or KEY=v1,v2,…"))?;
    let key = key.trim().to_string();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(format!(
            "--vary {arg:?}: the key {key:?} is not a dotted case-file key"
        ));
    }
    let parts: Vec<&str> = spec.split(':').collect();
    let values = if parts.len() == 3 {
        let num = |s: &str, what: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("--vary {arg:?}: {what} {s:?} is not a finite number"))
        };
        let (a, b, h) = (
            num(parts[0], "start")?,
            num(parts[1], "stop")?,
            num(parts[2], "step")?,
        );
        if h == 0.0 || (b - a) * h < 0.0 {
            return Err(format!(
                "--vary {arg:?}: the step {h} does not go from {a} to {b} (it must be non-zero \
                 and of the sign of stop − start)"
            ));
        }
        let n = ((b - a) / h + 1e-9).floor() + 1.0;
        if n > MAX_AXIS_VALUES as f64 {
            return Err(format!(
                "--vary {arg:?}: {n:e} values, more than {MAX_AXIS_VALUES}"
            ));
        }
        (0..n as usize)
            .map(|k| toml::Value::Float(a + k as f64 * h))
            .collect()
    } else if parts.len() == 1 {
        spec.split(',').map(token).collect::<Vec<_>>()
    } else {
        return Err(format!(
            "--vary {arg:?}: expected start:stop:step (three numbers) or a comma list"
        ));
    };
    if values.is_empty() || spec.trim().is_empty() {
        return Err(format!("--vary {arg:?}: no values"));
    }
    Ok(Axis { key, values })
}

/// The points of the product of `axes`, first axis slowest: one value index per axis.
pub fn points(axes: &[Axis]) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new()];
    for a in axes {
        out = out
            .into_iter()
            .flat_map(|p| {
                (0..a.values.len()).map(move |i| {
                    let mut q = p.clone();
                    q.push(i);
                    q
                })
            })
            .collect();
    }
    out
}

/// Writes `value` at the dotted `key` of the case document `doc` (a table; module docs):
/// missing tables are created, array indices must exist.
pub fn set(doc: &mut toml::Value, key: &str, value: &toml::Value) -> Result<(), String> {
    let segs: Vec<&str> = key.split('.').collect();
    let (last, path) = segs.split_last().expect("non-empty key");
    let mut cur = doc;
    let mut seen = String::new();
    for s in path {
        seen = if seen.is_empty() {
            s.to_string()
        } else {
            format!("{seen}.{s}")
        };
        cur = match cur {
            toml::Value::Table(t) => t
                .entry(s.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())),
            toml::Value::Array(a) => {
                let n = a.len();
                let i: usize = s.parse().map_err(|_| {
                    format!("--vary {key}: {seen:?} is an array of {n} entries: expected an index")
                })?;
                a.get_mut(i).ok_or_else(|| {
                    format!(
                        "--vary {key}: index {i} is out of range: the case has {n} entries there"
                    )
                })?
            }
            _ => return Err(format!("--vary {key}: {seen:?} is a value, not a table")),
        };
    }
    let toml::Value::Table(t) = cur else {
        return Err(format!("--vary {key}: {seen:?} is not a table"));
    };
    let v = match (t.get(*last), value) {
        (Some(toml::Value::Float(_)), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
        _ => value.clone(),
    };
    t.insert(last.to_string(), v);
    Ok(())
}

/// The value as the text a table cell shows (strings unquoted).
pub fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ranges include their end, lists keep their types, bad specs are refused by name.
    #[test]
    fn test_parse_vary() {
        let a = parse_vary("waves.period=4:16:0.5").unwrap();
        assert_eq!(a.values.len(), 25);
        assert_eq!(a.values[24], toml::Value::Float(16.0));
        let b = parse_vary("ptos.0.damping=1e5,2e5").unwrap();
        assert_eq!(
            b.values,
            vec![toml::Value::Float(1e5), toml::Value::Float(2e5)]
        );
        let c = parse_vary("waves.spectrum=JONSWAP,\"PM\"").unwrap();
        assert_eq!(c.values[1], toml::Value::String("PM".into()));
        for (bad, words) in [
            ("waves.period=4:16:0", "step 0"),
            ("waves.period=16:4:1", "sign"),
            ("waves.period", "KEY="),
            ("waves..period=1", "dotted"),
            ("waves.period=1:2", "start:stop:step"),
            ("waves.period=a:2:1", "start"),
        ] {
            let e = parse_vary(bad).unwrap_err();
            assert!(e.contains(words), "{bad}: {e}");
        }
        assert_eq!(points(&[a, b]).len(), 50);
    }

    /// Values land at their key; an integer over a float stays a float; bad paths are named.
    #[test]
    fn test_set() {
        let mut doc: toml::Value = toml::Value::Table(
            "[waves]\nperiod = 3.0\n[[ptos]]\ndamping = 1.0\n"
                .parse()
                .unwrap(),
        );
        set(&mut doc, "waves.period", &toml::Value::Integer(5)).unwrap();
        assert_eq!(doc["waves"]["period"], toml::Value::Float(5.0));
        set(&mut doc, "ptos.0.damping", &toml::Value::Float(2.0)).unwrap();
        assert_eq!(doc["ptos"][0]["damping"], toml::Value::Float(2.0));
        set(&mut doc, "simulation.dt", &toml::Value::Float(0.1)).unwrap();
        assert_eq!(doc["simulation"]["dt"], toml::Value::Float(0.1));
        let e = set(&mut doc, "ptos.3.damping", &toml::Value::Float(2.0)).unwrap_err();
        assert!(e.contains("index 3 is out of range"), "{e}");
        let e = set(&mut doc, "ptos.x.damping", &toml::Value::Float(2.0)).unwrap_err();
        assert!(e.contains("expected an index"), "{e}");
        let e = set(&mut doc, "waves.period.x", &toml::Value::Float(2.0)).unwrap_err();
        assert!(e.contains("not a table"), "{e}");
    }
}
