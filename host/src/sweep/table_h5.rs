//! The sweep table as HDF5 (`<case>_sweep.h5`), beside the CSV: one dataset per column of the
//! CSV, named as its header (`run`, each `--vary` key, each `COLUMN:STAT`, `status`, `seconds`),
//! one row per run in grid order; `columns` lists the names in the CSV's order and `case` holds
//! the case file's text. Statistics are f64 (NaN in a failed run's row: its `status` says why);
//! an axis is f64 when all its values are numbers, else text (the CSV's spelling). Read it with
//! h5py (`f["pto.power:mean"][:]`) or pandas (`pd.DataFrame({c: f[c][:] for c in f["columns"]})`).

use super::{grid, Sweep};
use hdf5::types::VarLenUnicode;
use std::path::Path;
use std::str::FromStr;

fn vlu(s: &str) -> Result<VarLenUnicode, String> {
    VarLenUnicode::from_str(s).map_err(|e| format!("cannot store text in HDF5 ({e})"))
}

/// One column of the table.
enum Column {
    Number(Vec<f64>),
    Text(Vec<String>),
}

impl Sweep {
    /// The table's columns (module docs), in the CSV's order.
    fn h5_columns(&self) -> Vec<(String, Column)> {
        let mut out = vec![(
            "run".to_string(),
            Column::Number((0..self.runs.len()).map(|k| k as f64).collect()),
        )];
        for (a, axis) in self.axes.iter().enumerate() {
            let values: Vec<&toml::Value> =
                self.runs.iter().map(|r| &axis.values[r.point[a]]).collect();
            let numbers: Option<Vec<f64>> = values
                .iter()
                .map(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
                .collect();
            let col = match numbers {
                Some(x) => Column::Number(x),
                None => Column::Text(values.iter().map(|v| grid::show(v)).collect()),
            };
            out.push((axis.key.clone(), col));
        }
        for (k, s) in self.stats.iter().enumerate() {
            let v = self
                .runs
                .iter()
                .map(|r| r.stats.as_ref().map_or(f64::NAN, |x| x[k]))
                .collect();
            out.push((format!("{}:{}", s.column, s.stat.name()), Column::Number(v)));
        }
        let status = self
            .runs
            .iter()
            .map(|r| {
                r.stats
                    .as_ref()
                    .err()
                    .cloned()
                    .unwrap_or_else(|| "ok".into())
            })
            .collect();
        out.push(("status".into(), Column::Text(status)));
        out.push((
            "seconds".into(),
            Column::Number(self.runs.iter().map(|r| r.seconds).collect()),
        ));
        out
    }

    /// Writes the table to `path` (module docs), replacing a file there. `case_text`: the case
    /// file's text.
    pub fn write_h5(&self, path: &Path, case_text: &str) -> Result<(), String> {
        let e = |what: String| move |err: hdf5::Error| format!("{}: {what}: {err}", path.display());
        if path.exists() {
            std::fs::remove_file(path)
                .map_err(|err| format!("{}: cannot replace: {err}", path.display()))?;
        }
        let f = hdf5::File::with_options()
            .with_fcpl(|p| p.obj_track_times(false))
            .create_excl(path)
            .map_err(e("cannot create".into()))?;
        let cols = self.h5_columns();
        for (name, col) in &cols {
            if name.contains('/') || name == "columns" || name == "case" {
                return Err(format!(
                    "{}: column {name:?} cannot be an HDF5 dataset name (no '/', not `columns` \
                     or `case`)",
                    path.display()
                ));
            }
            let made = match col {
                Column::Number(v) => f.new_dataset_builder().with_data(v).create(name.as_str()),
                Column::Text(v) => {
                    let t: Vec<VarLenUnicode> =
                        v.iter().map(|s| vlu(s)).collect::<Result<_, _>>()?;
                    f.new_dataset_builder().with_data(&t).create(name.as_str())
                }
            };
            made.map_err(e(format!("dataset `{name}`")))?;
        }
        let names: Vec<VarLenUnicode> =
            cols.iter().map(|(n, _)| vlu(n)).collect::<Result<_, _>>()?;
        f.new_dataset_builder()
            .with_data(&names)
            .create("columns")
            .map_err(e("dataset `columns`".into()))?;
        let case = f
            .new_dataset::<VarLenUnicode>()
            .shape(())
            .create("case")
            .map_err(e("dataset `case`".into()))?;
        case.write_scalar(&vlu(case_text)?)
            .map_err(e("dataset `case`".into()))?;
        f.flush().map_err(e("flushing".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::super::stats::{Stat, StatSpec};
    use super::super::{grid, Sweep, SweepRun};
    use hdf5::types::VarLenUnicode;

    /// Every column of the CSV is a dataset with the same values (statistics bit for bit, NaN
    /// and the error for a failed run), text axes as text, in the CSV's order.
    #[test]
    fn test_h5_table_holds_the_csv() {
        let s = Sweep {
            axes: vec![
                grid::parse_vary("waves.period=3,4").unwrap(),
                grid::parse_vary("waves.spectrum=PM,JONSWAP").unwrap(),
            ],
            stats: vec![StatSpec {
                column: "pto.power".into(),
                stat: Stat::Mean,
            }],
            runs: vec![
                SweepRun {
                    point: vec![0, 1],
                    stats: Ok(vec![0.1 + 0.2]),
                    seconds: 1.5,
                },
                SweepRun {
                    point: vec![1, 0],
                    stats: Err("it failed".into()),
                    seconds: 0.25,
                },
            ],
        };
        let dir = std::env::temp_dir().join(format!("hydrofmu-h5table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t_sweep.h5");
        s.write_h5(&path, "[simulation]\n").unwrap();
        // written twice: the file is replaced
        s.write_h5(&path, "[simulation]\n").unwrap();
        let f = hdf5::File::open(&path).unwrap();
        let names: Vec<String> = f
            .dataset("columns")
            .unwrap()
            .read_raw::<VarLenUnicode>()
            .unwrap()
            .iter()
            .map(|v| v.as_str().to_string())
            .collect();
        let header = s.csv().lines().next().unwrap().to_string();
        assert_eq!(names.join(","), header);
        let num = |n: &str| f.dataset(n).unwrap().read_raw::<f64>().unwrap();
        let text = |n: &str| -> Vec<String> {
            f.dataset(n)
                .unwrap()
                .read_raw::<VarLenUnicode>()
                .unwrap()
                .iter()
                .map(|v| v.as_str().to_string())
                .collect()
        };
        assert_eq!(num("run"), vec![0.0, 1.0]);
        assert_eq!(num("waves.period"), vec![3.0, 4.0]);
        assert_eq!(text("waves.spectrum"), vec!["JONSWAP", "PM"]);
        let p = num("pto.power:mean");
        assert_eq!(p[0].to_bits(), (0.1f64 + 0.2).to_bits());
        assert!(p[1].is_nan());
        assert_eq!(text("status"), vec!["ok", "it failed"]);
        assert_eq!(num("seconds"), vec![1.5, 0.25]);
        let case: VarLenUnicode = f.dataset("case").unwrap().read_scalar().unwrap();
        assert_eq!(case.as_str(), "[simulation]\n");
    }
}
