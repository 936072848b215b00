//! The Capytaine NetCDF reader (`hydrofmu::bem::capytaine::read`) on arbitrary file bytes:
//! NetCDF-3 (`CDF\x01`/`CDF\x02`) and NetCDF-4/HDF5 (`\x89HDF`) inputs must give `Ok` or a
//! `BemError`, never a panic, abort or hang. Seeds: a small Capytaine-layout NetCDF-3 file built
//! from the reference folder's sphere (5 frequencies kept; not committed), the tiny BEMIO h5
//! (an HDF5 file that is no NetCDF-4 dataset) and a header-only NetCDF-3 file.
#![no_main]

use hydrofmu_fuzz::{reference, scratch, scratch_file, seed, seeding, tiny_h5, verbose};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

/// Copies `src` (NetCDF-3) to `dst` with the `omega` dimension cut to 5 evenly spaced entries.
fn cut_nc3(src: &Path, dst: &Path) -> Result<(), String> {
    use netcdf3::{DataSet, DataVector as D, FileReader, FileWriter};
    let meta = FileReader::open(src).map_err(|e| format!("{e:?}"))?;
    let mut r = FileReader::open(src).map_err(|e| format!("{e:?}"))?;
    let ds_in = meta.data_set();
    let version = meta.version();
    let keep_dim = |name: &str, size: usize| -> Vec<usize> {
        if name == "omega" && size > 5 {
            (0..5).map(|k| k * (size - 1) / 4).collect()
        } else {
            (0..size).collect()
        }
    };
    let mut ds = DataSet::new();
    for d in ds_in.get_dims() {
        let n = keep_dim(d.name().as_str(), d.size()).len();
        ds.add_fixed_dim(d.name(), n)
            .map_err(|e| format!("{e:?}"))?;
    }
    for a in ds_in.get_global_attrs() {
        if let Some(s) = a.get_as_string() {
            ds.add_global_attr_string(a.name(), s)
                .map_err(|e| format!("{e:?}"))?;
        }
    }
    let mut data = Vec::new();
    for v in ds_in.get_vars() {
        let dims: Vec<String> = v.dim_names();
        ds.add_var(v.name(), &dims, v.data_type())
            .map_err(|e| format!("{e:?}"))?;
        for a in v.get_attrs() {
            let name = a.name();
            // a NaN attribute (xarray's `_FillValue`) makes the writer's variable lookup fail
            // (NaN != NaN); NaN is no fill value the reader needs for these files
            let has_nan = a.get_f64().is_some_and(|x| x.iter().any(|v| v.is_nan()))
                || a.get_f32().is_some_and(|x| x.iter().any(|v| v.is_nan()));
            if has_nan {
                continue;
            }
            let r = match a.data_type() {
                netcdf3::DataType::F64 => {
                    ds.add_var_attr_f64(v.name(), name, a.get_f64().unwrap().to_vec())
                }
                netcdf3::DataType::F32 => {
                    ds.add_var_attr_f32(v.name(), name, a.get_f32().unwrap().to_vec())
                }
                netcdf3::DataType::I32 => {
                    ds.add_var_attr_i32(v.name(), name, a.get_i32().unwrap().to_vec())
                }
                netcdf3::DataType::U8 => {
                    ds.add_var_attr_u8(v.name(), name, a.get_u8().unwrap().to_vec())
                }
                _ => Ok(()),
            };
            r.map_err(|e| format!("{e:?}"))?;
        }
        // the kept flat indices of the variable's row-major data
        let shape: Vec<usize> = v.get_dims().iter().map(|d| d.size()).collect();
        let keeps: Vec<Vec<usize>> = v
            .get_dims()
            .iter()
            .map(|d| keep_dim(d.name().as_str(), d.size()))
            .collect();
        let mut idx = vec![0usize];
        for (k, keep) in keeps.iter().enumerate() {
            let stride: usize = shape[k + 1..].iter().product();
            idx = idx
                .iter()
                .flat_map(|&b| keep.iter().map(move |&i| b + i * stride))
                .collect();
        }
        let raw = r.read_var(&v.name()).map_err(|e| format!("{e:?}"))?;
        let picked = match raw {
            D::F64(x) => D::F64(idx.iter().map(|&i| x[i]).collect()),
            D::F32(x) => D::F32(idx.iter().map(|&i| x[i]).collect()),
            D::I32(x) => D::I32(idx.iter().map(|&i| x[i]).collect()),
            D::I16(x) => D::I16(idx.iter().map(|&i| x[i]).collect()),
            D::I8(x) => D::I8(idx.iter().map(|&i| x[i]).collect()),
            D::U8(x) => D::U8(idx.iter().map(|&i| x[i]).collect()),
        };
        data.push((v.name(), picked));
    }
    let _ = std::fs::remove_file(dst);
    let mut w = FileWriter::open(dst).map_err(|e| format!("{e:?}"))?;
    w.set_def(&ds, version, 0).map_err(|e| format!("{e:?}"))?;
    for (name, d) in &data {
        let r = match d {
            D::F64(x) => w.write_var_f64(name, x),
            D::F32(x) => w.write_var_f32(name, x),
            D::I32(x) => w.write_var_i32(name, x),
            D::I16(x) => w.write_var_i16(name, x),
            D::I8(x) => w.write_var_i8(name, x),
            D::U8(x) => w.write_var_u8(name, x),
        };
        r.map_err(|e| format!("{e:?}"))?;
    }
    w.close().map_err(|e| format!("{e:?}"))
}

fuzz_target!(
    init: {
        if seeding() {
            seed("tiny_sphere_bemio.h5", tiny_h5());
            let mut hdr = b"CDF\x01".to_vec();
            hdr.extend_from_slice(&[0; 28]);
            seed("empty_classic.nc", &hdr);
            if let Some(r) = reference() {
                for case in ["sphere", "rm3"] {
                    let src = r.join(format!("bem/capytaine/{case}/{case}_hydrodynamics.nc"));
                    let dst = scratch().join(format!("{case}_cut.nc"));
                    match cut_nc3(&src, &dst) {
                        Ok(()) => seed(&format!("{case}_cut.nc"), &std::fs::read(&dst).unwrap()),
                        Err(e) => eprintln!("capytaine_nc seeds: {}: {e}", src.display()),
                    }
                }
            }
        }
    },
    |data: &[u8]| {
        let p = scratch_file("input.nc", data);
        let r = hydrofmu::bem::capytaine::read(&p);
        verbose(|| format!("capytaine_nc: {:?}", r.as_ref().map(|d| d.omega.len())));
    }
);
