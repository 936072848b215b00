//! A controller input file (ROSCO's `DISCON.IN`: lines `value ! Key - description`) written
//! anew with some values replaced — `[controller] overrides = { LoggingLevel = 0, PS_Mode = 0 }`
//! — so a case can switch a controller option (peak shaving off, no debug files) without editing
//! the library's own file. The copy keeps every other line as it is; quoted file names relative
//! to the original (ROSCO reads them relative to its input file: `PerfFileName`, `OL_Filename`)
//! that name an existing file become absolute, so the copy can live elsewhere.

use std::path::{Path, PathBuf};

/// An override's value: a number, or a list of numbers (a line of several values), or a string
/// (written quoted).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// One number (`LoggingLevel = 0`), written with Rust's shortest round-trip form.
    Number(f64),
    /// Several numbers on one line (`PC_GS_KP = [-1.0, -0.9]`), written space-separated.
    List(Vec<f64>),
    /// A string (`PerfFileName = "Cp_Ct_Cq.txt"`), written in double quotes as given.
    Text(String),
}

impl Value {
    fn render(&self) -> String {
        match self {
            Value::Number(v) => format!("{v}"),
            Value::List(v) => v
                .iter()
                .map(|x| format!("{x}"))
                .collect::<Vec<_>>()
                .join(" "),
            Value::Text(s) => format!("\"{s}\""),
        }
    }
}

/// The key of a `value ! Key - description` line.
fn key_of(line: &str) -> Option<&str> {
    let (_, rest) = line.split_once('!')?;
    rest.split_whitespace().next()
}

/// Writes `input` with `overrides` applied (module docs) to `out`; every override key must be
/// one of the file's keys. Returns `out`.
pub fn write_with_overrides(
    input: &Path,
    overrides: &[(String, Value)],
    out: &Path,
) -> Result<PathBuf, String> {
    let text = std::fs::read_to_string(input).map_err(|e| format!("{}: {e}", input.display()))?;
    let dir = input.parent().unwrap_or(Path::new("."));
    let mut used = vec![false; overrides.len()];
    let mut lines = Vec::new();
    for line in text.lines() {
        let Some(key) = key_of(line).filter(|_| !line.trim_start().starts_with('!')) else {
            lines.push(line.to_string());
            continue;
        };
        let comment = &line[line.find('!').expect("a key line has a '!'")..];
        if let Some(i) = overrides.iter().position(|(k, _)| k == key) {
            used[i] = true;
            lines.push(format!("{:<19} {comment}", overrides[i].1.render()));
            continue;
        }
        let value = line[..line.find('!').expect("a key line has a '!'")].trim();
        if let Some(name) = value.strip_prefix('"').and_then(|v| v.strip_suffix('"')) {
            let p = Path::new(name);
            if p.is_relative() && dir.join(p).is_file() {
                let abs = dir
                    .join(p)
                    .canonicalize()
                    .map_err(|e| format!("{}: {key} = {name:?}: {e}", input.display()))?;
                lines.push(format!("\"{}\" {comment}", abs.display()));
                continue;
            }
        }
        lines.push(line.to_string());
    }
    if let Some(i) = used.iter().position(|u| !u) {
        return Err(format!(
            "[controller] overrides: {} is not a key of {} \
             (keys are the words after `!` on its value lines)",
            overrides[i].0,
            input.display()
        ));
    }
    let mut s = lines.join("\n");
    s.push('\n');
    std::fs::write(out, s).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_discon_input_overrides_and_absolute_paths() {
        let dir =
            std::env::temp_dir().join(format!("hydrofmu-discon-input-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("perf.txt"), "x").unwrap();
        let input = dir.join("sub/in.IN");
        std::fs::write(
            &input,
            "! header\n2   ! LoggingLevel - debug\n\"../perf.txt\"   ! PerfFileName - table\n\
             \"unused\" ! OL_Filename - none\n1 2 3  ! Gains - list\n",
        )
        .unwrap();
        let out = dir.join("out.IN");
        write_with_overrides(
            &input,
            &[
                ("LoggingLevel".into(), Value::Number(0.0)),
                ("Gains".into(), Value::List(vec![4.0, 5.0])),
            ],
            &out,
        )
        .unwrap();
        let s = std::fs::read_to_string(&out).unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "! header");
        assert!(
            lines[1].starts_with("0 ") && lines[1].contains("! LoggingLevel"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].starts_with(&format!(
                "\"{}",
                dir.canonicalize().unwrap().join("perf.txt").display()
            )),
            "{}",
            lines[2]
        );
        assert!(lines[3].starts_with("\"unused\""));
        assert!(lines[4].starts_with("4 5 "));
        let e = write_with_overrides(&input, &[("NoSuchKey".into(), Value::Number(1.0))], &out)
            .unwrap_err();
        assert!(e.contains("NoSuchKey") && e.contains("in.IN"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
