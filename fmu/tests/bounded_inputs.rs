//! Coefficient files that declare huge sizes, or whose values overflow once dimensional, are
//! refused with a [`BemError`] naming the file, the dataset, the declared size and the limit —
//! before anything of that size is allocated or read (issue 17). Each test crafts a small HDF5
//! file whose dataset *declares* 10⁹ elements through chunked storage with no chunk written (a
//! few kB on disk); before the fix the reader allocated and filled 8 GB for it.
//! Reference: `$HYDRO_REFERENCE_DIR/bem/bemio/sphere_wamit.h5` (copied, then edited; skipped
//! with one line when absent).

use hydrofmu::bem::limits;
use hydrofmu::{BemData, BemError};
use std::path::{Path, PathBuf};

/// 10⁹: the declared length of the crafted datasets (8 GB as f64, never written).
const HUGE: usize = 1_000_000_000;

mod common;
use common::reference;

/// A copy of the reference sphere file in a temp dir, edited by `edit`.
fn crafted(test: &str, edit: impl FnOnce(&hdf5::File)) -> Option<PathBuf> {
    let src = reference(test)?;
    let dir = std::env::temp_dir().join(format!("hydrofmu_bounded_{test}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("crafted.h5");
    std::fs::copy(&src, &path).unwrap();
    {
        let f = hdf5::File::open_rw(&path).unwrap();
        edit(&f);
    }
    Some(path)
}

/// Replaces `name` by an f64 dataset declaring `shape` (chunked, nothing written).
fn declare_huge_f64<D>(f: &hdf5::File, name: &str, shape: D, chunk: D)
where
    D: hdf5::Dimension + Into<hdf5::Extents>,
{
    if f.link_exists(name) {
        f.unlink(name).unwrap();
    }
    f.new_dataset::<f64>()
        .chunk(chunk)
        .shape(shape)
        .create(name)
        .unwrap();
}

/// Rewrites the f64 dataset `name` with element `index` (row-major) set to `value`.
fn set_element(f: &hdf5::File, name: &str, index: usize, value: f64) {
    let ds = f.dataset(name).unwrap();
    let shape = ds.shape();
    let mut v: Vec<f64> = ds.read_raw().unwrap();
    v[index] = value;
    f.unlink(name).unwrap();
    f.new_dataset::<f64>()
        .shape(shape)
        .create(name)
        .unwrap()
        .write_raw(&v)
        .unwrap();
}

fn read_err(path: &Path) -> (BemError, String) {
    let e = BemData::read(path).expect_err("the crafted file must be refused");
    let msg = e.to_string();
    assert!(
        msg.contains("crafted."),
        "the message names the file: {msg}"
    );
    (e, msg)
}

fn cleanup(path: &Path) {
    let _ = std::fs::remove_dir_all(path.parent().unwrap());
}

/// A frequency vector declaring 10⁹ values is refused unread: the error names
/// `simulation_parameters/w`, the declared count and the limit (`MAX_FREQUENCIES`).
#[test]
fn test_bemio_huge_frequency_vector_refused_unread() {
    let Some(p) = crafted("omega", |f| {
        declare_huge_f64(f, "simulation_parameters/w", HUGE, 1024)
    }) else {
        return;
    };
    let (_, msg) = read_err(&p);
    assert!(msg.contains("simulation_parameters/w"), "{msg}");
    assert!(msg.contains(&HUGE.to_string()), "{msg}");
    assert!(msg.contains(&limits::MAX_FREQUENCIES.to_string()), "{msg}");
    cleanup(&p);
}

/// A coefficient array declaring (6, 6, 10⁹) elements is refused by its shape before it is
/// read: the error names the dataset, the declared shape and the element limit.
#[test]
fn test_bemio_huge_coefficient_dataset_refused_unread() {
    let name = "body1/hydro_coeffs/added_mass/all";
    let Some(p) = crafted("added_mass", |f| {
        declare_huge_f64(f, name, (6, 6, HUGE), (6, 6, 1024))
    }) else {
        return;
    };
    let (e, msg) = read_err(&p);
    assert!(matches!(e, BemError::Shape { .. }), "{e:?}");
    assert!(msg.contains(name), "{msg}");
    assert!(msg.contains(&format!("[6, 6, {HUGE}]")), "{msg}");
    cleanup(&p);
}

/// A scalar (`disp_vol`) declaring 10⁹ elements: the generic numeric read checks the declared
/// element count against `MAX_DATASET_ELEMENTS` first.
#[test]
fn test_bemio_huge_scalar_refused_by_element_limit() {
    let name = "body1/properties/disp_vol";
    let Some(p) = crafted("disp_vol", |f| declare_huge_f64(f, name, HUGE, 4096)) else {
        return;
    };
    let (_, msg) = read_err(&p);
    assert!(msg.contains(name), "{msg}");
    assert!(msg.contains("[1000000000]"), "{msg}");
    assert!(
        msg.contains(&limits::MAX_DATASET_ELEMENTS.to_string()),
        "{msg}"
    );
    cleanup(&p);
}

/// A fixed-length text dataset declaring 10⁹ names: only the first element is read (the file
/// loads; the unwritten name reads as the empty fill value) instead of 10⁹ × 16 bytes.
#[test]
fn test_bemio_huge_fixed_text_reads_only_first_element() {
    use hdf5::types::FixedAscii;
    let name = "body1/properties/name";
    let Some(p) = crafted("name_fixed", |f| {
        if f.link_exists(name) {
            f.unlink(name).unwrap();
        }
        f.new_dataset::<FixedAscii<16>>()
            .chunk(4096)
            .shape(HUGE)
            .create(name)
            .unwrap();
    }) else {
        return;
    };
    let start = std::time::Instant::now();
    let d = BemData::read(&p).expect("a huge fixed-length text dataset reads its first element");
    assert_eq!(
        d.bodies[0].name, "",
        "the fill value of the unwritten first element"
    );
    // not a timing test: 1.6e10 bytes cannot be touched in this time on any machine
    assert!(start.elapsed().as_secs() < 60);
    cleanup(&p);
}

/// A variable-length text dataset declaring 10⁹ elements is refused unread (its strings would
/// all be read): the error names the dataset and `MAX_TEXT_ELEMENTS`.
#[test]
fn test_bemio_huge_varlen_text_refused() {
    use hdf5::types::VarLenUnicode;
    let name = "body1/properties/name";
    let Some(p) = crafted("name_varlen", |f| {
        if f.link_exists(name) {
            f.unlink(name).unwrap();
        }
        f.new_dataset::<VarLenUnicode>()
            .chunk(4096)
            .shape(HUGE)
            .create(name)
            .unwrap();
    }) else {
        return;
    };
    let (_, msg) = read_err(&p);
    assert!(msg.contains(name), "{msg}");
    assert!(
        msg.contains(&limits::MAX_TEXT_ELEMENTS.to_string()),
        "{msg}"
    );
    cleanup(&p);
}

/// 3000 body groups: refused after `MAX_BODIES` + 1 groups are seen, before the
/// (Nω, 6N, 6N) arrays are allocated; the error names the groups and the limit.
#[test]
fn test_bemio_too_many_bodies_refused() {
    let Some(p) = crafted("bodies", |f| {
        for b in 2..=3000 {
            f.create_group(&format!("body{b}")).unwrap();
        }
    }) else {
        return;
    };
    let (_, msg) = read_err(&p);
    assert!(msg.contains("body1..bodyN"), "{msg}");
    assert!(msg.contains(&limits::MAX_BODIES.to_string()), "{msg}");
    assert!(msg.contains("MAX_BODIES"), "{msg}");
    cleanup(&p);
}

/// K(t) = 1e308 is finite as stored but 1e308 · ρ = inf once dimensional: refused after the
/// scaling, naming the K dataset (before the fix it was accepted and the heave radiation force
/// became inf/NaN).
#[test]
fn test_bemio_kernel_overflowing_after_scaling_refused() {
    let name = "body1/hydro_coeffs/radiation_damping/impulse_response_fun/K";
    let Some(p) = crafted("kernel", |f| {
        set_element(f, name, 2 * 6 * 50 + 2 * 50, 1e308)
    }) else {
        return;
    };
    let (_, msg) = read_err(&p);
    assert!(msg.contains(name), "{msg}");
    assert!(msg.contains("inf"), "{msg}");
    assert!(msg.contains("dimensionalization"), "{msg}");
    cleanup(&p);
}

/// The same for the excitation (X = ρg X̂): 1e305 · 1000 · 9.81 = inf.
#[test]
fn test_bemio_excitation_overflowing_after_scaling_refused() {
    let name = "body1/hydro_coeffs/excitation/re";
    let Some(p) = crafted("excitation", |f| set_element(f, name, 3, 1e305)) else {
        return;
    };
    let (_, msg) = read_err(&p);
    assert!(msg.contains("body1/hydro_coeffs/excitation"), "{msg}");
    assert!(msg.contains("inf"), "{msg}");
    cleanup(&p);
}

/// The fallible allocation behind the readers: a declared (2²⁰, 2²⁰, 1) array is refused by
/// `MAX_ARRAY_ELEMENTS`, naming the dataset, not allocated.
#[test]
fn test_limits_zeros3_refuses_huge_shapes() {
    let e = limits::zeros3(Path::new("f.h5"), "x/all", (1 << 20, 1 << 20, 1), 0.0f64)
        .expect_err("2^40 elements");
    let msg = e.to_string();
    assert!(msg.contains("x/all") && msg.contains("f.h5"), "{msg}");
    assert!(
        msg.contains(&limits::MAX_ARRAY_ELEMENTS.to_string()),
        "{msg}"
    );
    let a = limits::zeros3(Path::new("f.h5"), "x", (2, 3, 4), 0.0f64).unwrap();
    assert_eq!(a.shape(), &[2, 3, 4]);
}

/// A temp dir for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hydrofmu_bounded_{test}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A classic NetCDF-3 (`CDF\x01`) header declaring the dimension `omega` of 10⁸ and the double
/// variable `added_mass(omega)`, with no data: 800 MB declared in a ~100-byte file.
fn netcdf3_header_only() -> Vec<u8> {
    let mut b = Vec::new();
    let name = |b: &mut Vec<u8>, s: &str| {
        b.extend_from_slice(&(s.len() as u32).to_be_bytes());
        b.extend_from_slice(s.as_bytes());
        b.resize(b.len().div_ceil(4) * 4, 0);
    };
    b.extend_from_slice(b"CDF\x01");
    b.extend_from_slice(&0u32.to_be_bytes()); // numrecs
    b.extend_from_slice(&0x0Au32.to_be_bytes()); // NC_DIMENSION
    b.extend_from_slice(&1u32.to_be_bytes());
    name(&mut b, "omega");
    b.extend_from_slice(&100_000_000u32.to_be_bytes());
    b.extend_from_slice(&[0; 8]); // no global attributes
    b.extend_from_slice(&0x0Bu32.to_be_bytes()); // NC_VARIABLE
    b.extend_from_slice(&1u32.to_be_bytes());
    name(&mut b, "added_mass");
    b.extend_from_slice(&1u32.to_be_bytes()); // one dimension
    b.extend_from_slice(&0u32.to_be_bytes()); // dimid 0
    b.extend_from_slice(&[0; 8]); // no attributes
    b.extend_from_slice(&6u32.to_be_bytes()); // NC_DOUBLE
    b.extend_from_slice(&800_000_000u32.to_be_bytes()); // vsize
    let begin = b.len() as u32 + 4;
    b.extend_from_slice(&begin.to_be_bytes());
    b
}

/// A NetCDF-3 Capytaine file whose `added_mass` declares 10⁸ doubles in a file of ~100 bytes
/// is refused unread (an uncompressed variable cannot hold more elements than the file has
/// bytes): the error names the file, the variable and the declared shape.
#[test]
fn test_capytaine_netcdf3_declared_beyond_file_size_refused() {
    let dir = temp_dir("nc3");
    let p = dir.join("crafted.nc");
    std::fs::write(&p, netcdf3_header_only()).unwrap();
    let (_, msg) = read_err(&p);
    assert!(msg.contains("added_mass"), "{msg}");
    assert!(msg.contains("[100000000]"), "{msg}");
    assert!(msg.contains("file's size"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A NetCDF-4 (HDF5) Capytaine file whose `added_mass` declares (10⁹, 6, 6) values, chunked
/// and unwritten: refused by `MAX_DATASET_ELEMENTS` before the read.
#[test]
fn test_capytaine_netcdf4_huge_variable_refused() {
    let dir = temp_dir("nc4");
    let p = dir.join("crafted.nc");
    {
        let f = hdf5::File::create(&p).unwrap();
        declare_huge_f64(&f, "added_mass", (HUGE, 6, 6), (1024, 6, 6));
    }
    let (_, msg) = read_err(&p);
    assert!(msg.contains("added_mass"), "{msg}");
    assert!(msg.contains(&format!("[{HUGE}, 6, 6]")), "{msg}");
    assert!(
        msg.contains(&limits::MAX_DATASET_ELEMENTS.to_string()),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A WAMIT `.out` listing 3000 bodies (3000 `XBODY` lines, 200 kB of text) is refused by
/// `MAX_BODIES` before the (Nω, 18000, 18000) arrays are allocated.
/// Reference: `$HYDRO_REFERENCE_DIR/bem/wamit/sphere/` (copied, the `.out` edited).
#[test]
fn test_wamit_too_many_bodies_refused() {
    let Some(sphere) = reference("wamit_bodies") else {
        return;
    };
    let src = sphere.parent().unwrap().join("../wamit/sphere");
    let dir = temp_dir("wamit");
    for ext in ["1", "3", "hst"] {
        std::fs::copy(
            src.join(format!("sphere.{ext}")),
            dir.join(format!("crafted.{ext}")),
        )
        .unwrap();
    }
    // the body block, XBODY … Center of Gravity, repeated 3000 times
    let out = std::fs::read_to_string(src.join("sphere.out")).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    let a = lines.iter().position(|l| l.contains("XBODY")).unwrap();
    let b = a + lines[a..]
        .iter()
        .position(|l| l.contains("Center of Gravity"))
        .unwrap();
    let block = lines[a..=b].join("\n") + "\n";
    let mut text = lines[..a].join("\n") + "\n";
    text.push_str(&block.repeat(3000));
    text.push_str(&(lines[b + 1..].join("\n") + "\n"));
    let p = dir.join("crafted.out");
    std::fs::write(&p, text).unwrap();
    let (_, msg) = read_err(&p);
    assert!(msg.contains("3000"), "{msg}");
    assert!(msg.contains("MAX_BODIES"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// NetCDF-3 headers whose list counts the file cannot hold — 2³¹ − 1 dimensions, a name of
/// 2³¹ − 1 bytes, 2³¹ − 1 global attribute values — are refused by the header walk before the
/// `netcdf3` crate sizes its lists from them (the first made it allocate 64 GB and abort).
#[test]
fn test_capytaine_netcdf3_header_counts_refused() {
    let dir = temp_dir("nc3hdr");
    let be = |x: u32| x.to_be_bytes();
    let max = 0x7FFF_FFFFu32;
    let headers: [(Vec<u8>, &str); 3] = [
        (
            [&b"CDF\x01"[..], &be(0), &be(0x0A), &be(max)].concat(),
            "dimensions",
        ),
        (
            [&b"CDF\x01"[..], &be(0), &be(0x0A), &be(1), &be(max)].concat(),
            "dimension name",
        ),
        (
            [
                &b"CDF\x01"[..],
                &be(0),
                &[0; 8],
                &be(0x0C),
                &be(1),
                &be(1),
                b"x\0\0\0",
                &be(6),
                &be(max),
            ]
            .concat(),
            "attribute values",
        ),
    ];
    for (k, (bytes, what)) in headers.iter().enumerate() {
        let p = dir.join(format!("crafted.{k}.nc"));
        // room for the counts before the bad one
        std::fs::write(&p, [&bytes[..], &[0; 64]].concat()).unwrap();
        let (_, msg) = read_err(&p);
        assert!(msg.contains("NetCDF-3 header"), "{msg}");
        assert!(
            msg.contains(&max.to_string()) && msg.contains(what),
            "{msg}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A negative displaced volume (the body sank to −9 m under its "buoyancy") and one whose
/// buoyancy ρgV overflows (reported as a singular system matrix) are refused, naming
/// `body1/properties/disp_vol` and the value.
#[test]
fn test_bemio_implausible_displaced_volume_refused() {
    let name = "body1/properties/disp_vol";
    for (test, v) in [("vol_neg", -0.5), ("vol_huge", 1e308)] {
        let Some(p) = crafted(test, |f| set_element(f, name, 0, v)) else {
            return;
        };
        let (_, msg) = read_err(&p);
        assert!(msg.contains(name), "{msg}");
        assert!(msg.contains("must be ≥ 0 with a finite buoyancy"), "{msg}");
        cleanup(&p);
    }
}

/// The `bemio_h5` fuzzer's `vlen_string_null`: a body name stored as a NULL variable-length
/// string killed the process (strlen of NULL in hdf5-types' `as_str`); it is refused, naming
/// the dataset.
#[test]
fn test_bemio_null_vlen_string_refused() {
    let path = regression_file("vlen_string_null");
    let (_, msg) = read_err(&path);
    // HDF5 2.x refuses the dataset at open ("invalid dataset size"); the NULL check in
    // `H5::string` stays for the strings libhdf5 does hand back as NULL
    assert!(
        msg.contains("`body1/properties/name`")
            && (msg.contains("NULL variable-length string") || msg.contains("file corruption")),
        "{msg}"
    );
    cleanup(&path);
}

/// The `bemio_h5` fuzzer's `vlen_seq_len_huge` (and `…_water_depth`): a variable-length string
/// whose stored descriptor declares a sequence of ~2 GB in a 31 kB file. libhdf5 grows and
/// zeroes its conversion buffer to that length before reading (27.4 s and 2.3 GB peak RSS to an
/// error); the descriptors are read first and the dataset is refused, naming it, the declared
/// bytes and the limit (`bem::h5_vlen_guard`).
#[test]
fn test_bemio_huge_vlen_string_length_refused_unread() {
    for (file, dataset, bytes) in [
        ("vlen_seq_len_huge", "`body1/properties/name`", "2383917056"),
        (
            "vlen_seq_len_huge_water_depth",
            "`simulation_parameters/water_depth`",
            "1946157064",
        ),
    ] {
        let path = regression_file(file);
        let (_, msg) = read_err(&path);
        assert!(
            msg.contains(dataset)
                && msg.contains(&format!("variable-length strings of {bytes} bytes"))
                && msg.contains("MAX_TEXT_BYTES"),
            "{file}: {msg}"
        );
        cleanup(&path);
    }
}

/// Copies the fuzz finding `fuzz/regressions/bemio_h5/<name>` to a fresh `crafted.h5`.
fn regression_file(name: &str) -> PathBuf {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/regressions/bemio_h5")
        .join(name);
    let dir = std::env::temp_dir().join(format!("hydrofmu_bounded_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("crafted.h5");
    std::fs::copy(&src, &path).unwrap();
    path
}

/// Fuzz finding `bemio_h5/h5hg_read_segv`: a corrupt symbol table under `body1`, whose
/// variable-length `name` then points into a global heap object that is not there. HDF5 1.10
/// (hdf5-sys 0.8) read it and died in `H5HG_read` (SIGSEGV); HDF5 2.x refuses the group, and
/// the reader reports the group it cannot list instead of a "missing dataset".
#[test]
fn test_bemio_corrupt_group_refused_not_crashed() {
    let path = regression_file("h5hg_read_segv");
    let (_, msg) = read_err(&path);
    assert!(
        msg.contains("`body1`") && msg.contains("cannot list the group"),
        "{msg}"
    );
    cleanup(&path);
}

/// Fuzz finding `bemio_h5/h5c_load_entry_huge_alloc`: metadata entries declaring 2^51 bytes
/// (HDF5 1.10 asked malloc for them): HDF5 2.x finds the `bem_data` group's object past the
/// end of the file and the reader names that group as corrupt.
#[test]
fn test_bemio_huge_metadata_entry_refused() {
    let path = regression_file("h5c_load_entry_huge_alloc");
    let (_, msg) = read_err(&path);
    assert!(
        msg.contains("`bem_data`") && msg.contains("cannot list the group"),
        "{msg}"
    );
    cleanup(&path);
}

/// Fuzz finding `bemio_h5/h5hg_deserialize_hang`: a global heap collection with a free-space
/// object of size 0, on which libhdf5's decoder (1.10 and 2.3 alike) loops forever. Refused by
/// the heap guard (`fmu/src/bem/h5_heap_guard.rs`) before libhdf5 opens the file, naming the
/// byte offsets; without the guard this test never ends.
#[test]
fn test_bemio_global_heap_loop_refused() {
    let path = regression_file("h5hg_deserialize_hang");
    let (_, msg) = read_err(&path);
    assert!(
        msg.contains("global heap collection at byte 6528") && msg.contains("size 0"),
        "{msg}"
    );
    cleanup(&path);
}
