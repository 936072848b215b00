//! Every reader error names the file and the dataset (the standard: bad input gets a clear
//! error that names the file, the dataset and the expected form). Corrupted copies of the WAMIT
//! sphere file are made in a temporary folder.

use hydrofmu::bem::{BemData, BemError};
use hydrofmu_verification::reference_file;
use std::path::{Path, PathBuf};

const BODY: &str = "body1/hydro_coeffs";

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hydrofmu-bem-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn copy_of(src: &Path, name: &str) -> PathBuf {
    let p = scratch(name);
    std::fs::copy(src, &p).unwrap();
    p
}

fn source(test: &str) -> Option<PathBuf> {
    reference_file(test, "bem/bemio/sphere_wamit.h5")
}

fn err_of(p: &Path) -> (BemError, String) {
    let e = BemData::read(p).expect_err("corrupted file must be rejected");
    let m = e.to_string();
    (e, m)
}

fn assert_names(msg: &str, file: &Path, dataset: &str) {
    assert!(
        msg.contains(&file.display().to_string()),
        "message does not name the file: {msg}"
    );
    assert!(
        msg.contains(dataset),
        "message does not name `{dataset}`: {msg}"
    );
}

#[test]
fn test_bem_errors_missing_file() {
    let p = scratch("does_not_exist.h5");
    let (e, m) = err_of(&p);
    assert!(matches!(e, BemError::Open { .. }));
    assert!(m.contains("does_not_exist.h5"), "{m}");
}

#[test]
fn test_bem_errors_not_hdf5() {
    let p = scratch("garbage.h5");
    std::fs::write(&p, b"this is not an HDF5 file").unwrap();
    let (e, m) = err_of(&p);
    assert!(matches!(e, BemError::Open { .. }), "{m}");
    assert!(m.contains("garbage.h5") && m.contains("HDF5"), "{m}");
}

#[test]
fn test_bem_errors_missing_dataset() {
    let Some(src) = source("test_bem_errors_missing_dataset") else {
        return;
    };
    for ds in [
        format!("{BODY}/added_mass/all"),
        format!("{BODY}/linear_restoring_stiffness"),
        "simulation_parameters/w".to_string(),
        "body1/properties/cg".to_string(),
    ] {
        let p = copy_of(&src, "missing.h5");
        {
            let f = hdf5::File::open_rw(&p).unwrap();
            f.unlink(&ds).unwrap();
        }
        let (e, m) = err_of(&p);
        assert!(matches!(e, BemError::Missing { .. }), "{ds}: {m}");
        assert_names(&m, &p, &ds);
    }
}

#[test]
fn test_bem_errors_wrong_shape() {
    let Some(src) = source("test_bem_errors_wrong_shape") else {
        return;
    };
    let ds = format!("{BODY}/radiation_damping/all");
    let p = copy_of(&src, "shape.h5");
    {
        let f = hdf5::File::open_rw(&p).unwrap();
        f.unlink(&ds).unwrap();
        let data = ndarray::Array3::<f64>::zeros((6, 5, 240));
        f.new_dataset_builder()
            .with_data(&data)
            .create(ds.as_str())
            .unwrap();
    }
    let (e, m) = err_of(&p);
    assert!(matches!(e, BemError::Shape { .. }), "{m}");
    assert_names(&m, &p, &ds);
    assert!(
        m.contains("[6, 6, 240]") && m.contains("[6, 5, 240]"),
        "expected and found shapes: {m}"
    );
}

#[test]
fn test_bem_errors_nan_and_inf() {
    let Some(src) = source("test_bem_errors_nan_and_inf") else {
        return;
    };
    for (ds, bad) in [
        (format!("{BODY}/added_mass/all"), f64::NAN),
        (format!("{BODY}/excitation/re"), f64::INFINITY),
        (
            format!("{BODY}/radiation_damping/impulse_response_fun/K"),
            f64::NAN,
        ),
    ] {
        let p = copy_of(&src, "nan.h5");
        {
            let f = hdf5::File::open_rw(&p).unwrap();
            let d = f.dataset(&ds).unwrap();
            let mut v: ndarray::ArrayD<f64> = d.read_dyn().unwrap();
            v.as_slice_mut().unwrap()[7] = bad;
            d.write(&v).unwrap();
        }
        let (e, m) = err_of(&p);
        assert!(matches!(e, BemError::NonFinite { .. }), "{ds}: {m}");
        assert_names(&m, &p, &ds);
    }
}

#[test]
fn test_bem_errors_frequencies_not_increasing() {
    let Some(src) = source("test_bem_errors_frequencies_not_increasing") else {
        return;
    };
    let ds = "simulation_parameters/w";
    let p = copy_of(&src, "order.h5");
    {
        let f = hdf5::File::open_rw(&p).unwrap();
        let d = f.dataset(ds).unwrap();
        let mut v: ndarray::ArrayD<f64> = d.read_dyn().unwrap();
        v.as_slice_mut().unwrap().swap(10, 11);
        d.write(&v).unwrap();
    }
    let (e, m) = err_of(&p);
    assert!(
        matches!(e, BemError::NotIncreasing { index: 11, .. }),
        "{m}"
    );
    assert_names(&m, &p, ds);
}

#[test]
fn test_bem_errors_depth_text() {
    let Some(src) = source("test_bem_errors_depth_text") else {
        return;
    };
    let ds = "simulation_parameters/water_depth";
    let p = copy_of(&src, "depth.h5");
    {
        let f = hdf5::File::open_rw(&p).unwrap();
        f.unlink(ds).unwrap();
        let s: hdf5::types::VarLenUnicode = "deep-ish".parse().unwrap();
        f.new_dataset::<hdf5::types::VarLenUnicode>()
            .create(ds)
            .unwrap()
            .write_scalar(&s)
            .unwrap();
    }
    let (e, m) = err_of(&p);
    assert!(matches!(e, BemError::Invalid { .. }), "{m}");
    assert_names(&m, &p, ds);
    assert!(m.contains("infinite"), "names the expected form: {m}");
}
