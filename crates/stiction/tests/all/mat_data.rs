//! MATLAB `.mat` files as data files (`scenario/data_mat.rs`), against fixtures written by an
//! independent writer (scipy.io.savemat, `tests/data/mat/make.py`): vectors either way round,
//! matrix columns by `name(:,k)`, every numeric class as f64 (int32 among them, which the
//! `matfile` crate refuses), compressed or not; and every way a variable can be wrong named in
//! the error.

use std::path::PathBuf;
use stiction::scenario::data_file::{read_columns, read_columns_with_gaps};
use stiction::Experiment;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/mat").join(name)
}

fn want(cols: &[&str]) -> Vec<(String, String)> {
    cols.iter().map(|c| (format!("data.columns.{c}"), c.to_string())).collect()
}

#[test]
fn vectors_matrix_columns_and_every_class_read_as_the_writer_wrote_them() {
    for file in ["columns.mat", "compressed.mat"] {
        let (cols, rows) =
            read_columns(&fixture(file), b',', &want(&["t", "x", "f", "k", "M(:,2)", "M(:,3)"])).unwrap();
        assert_eq!(rows, 12, "{file}");
        for i in 0..12 {
            let t = 0.1 * i as f64;
            assert_eq!(cols[0][i], t, "{file}: t");
            // the writer's sin and ours may differ in the last digit
            assert!((cols[1][i] - t.sin()).abs() <= 2e-16, "{file}: x (double, n x 1)");
            // single precision, a 1 x n row vector
            assert!(
                (cols[2][i] - t.cos()).abs() <= 6e-8 && cols[2][i] == f64::from(cols[2][i] as f32),
                "{file}: f"
            );
            assert_eq!(cols[3][i], 3.0 * i as f64, "{file}: k (int32)");
            assert_eq!(cols[4][i], 2.0 * t, "{file}: M(:,2)");
            assert_eq!(cols[5][i], 3.0 * t, "{file}: M(:,3)");
        }
        let (ints, _) = read_columns(&fixture(file), b',', &want(&["i16", "u8", "i64", "b"])).unwrap();
        for i in 0..12 {
            let k = i as f64;
            assert_eq!(
                [ints[0][i], ints[1][i], ints[2][i], ints[3][i]],
                [k - 5.0, k, -7.0 * k, k % 2.0],
                "{file}"
            );
        }
    }
}

#[test]
fn a_wrong_variable_is_an_error_naming_it() {
    let err = |cols: &[&str]| read_columns(&fixture("columns.mat"), b',', &want(cols)).unwrap_err();
    let e = err(&["t", "y"]);
    assert_eq!(e.path, "data.columns.y");
    assert!(e.message.contains("no variable `y`") && e.message.contains("`M` (12 x 3 double)"), "{e}");
    assert!(e.message.contains("`k` (12 x 1 int32)") && e.message.contains("`name` (1 x 5 char)"), "{e}");
    // a char array is not a column
    let e = err(&["name"]);
    assert!(
        e.path == "data.columns.name" && e.message.contains("`name`") && e.message.contains("a char array"),
        "{e}"
    );
    let e = err(&["M"]);
    assert!(e.message.contains("12 x 3 matrix") && e.message.contains("`M(:,1)` … `M(:,3)`"), "{e}");
    let e = err(&["M(:,4)"]);
    assert!(e.message.contains("has 3 columns, not 4"), "{e}");
    let e = err(&["c"]);
    assert!(e.path == "data.columns.c" && e.message.contains("complex"), "{e}");
    let e = err(&["t", "s"]);
    assert!(e.path == "data.columns.s" && e.message.contains("1 values and `t` 12"), "{e}");
}

#[test]
fn a_gap_is_refused_with_its_row_or_kept_for_a_plot() {
    let e = read_columns(&fixture("gap.mat"), b',', &want(&["t", "x"])).unwrap_err();
    assert!(e.path == "data.columns.x" && e.message.contains("row 3") && e.message.contains("NaN"), "{e}");
    let (cols, _) = read_columns_with_gaps(&fixture("gap.mat"), b',', &want(&["t", "x"])).unwrap();
    assert!(cols[1][2].is_nan() && (cols[1][3] - 0.3f64.sin()).abs() <= 2e-16);
}

#[test]
fn a_v73_file_and_a_file_that_is_no_mat_are_refused_with_what_to_do() {
    let d = std::env::temp_dir().join(format!("stiction-mat-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    // the header MATLAB writes for -v7.3 (an HDF5 file behind a 512-byte user block)
    let mut head = format!(
        "{:<116}",
        "MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Fri Dec 25 2026 HDF5 schema 1.00 ."
    )
    .into_bytes();
    head.extend([0u8; 8]);
    head.extend([0x00, 0x02, b'I', b'M']);
    head.resize(512, 0);
    std::fs::write(d.join("v73.mat"), &head).unwrap();
    let e = read_columns(&d.join("v73.mat"), b',', &want(&["t"])).unwrap_err();
    assert!(e.path == "data.file" && e.message.contains("7.3 (HDF5)") && e.message.contains("-v7"), "{e}");
    std::fs::write(d.join("text.mat"), "t,x\n0,1\n").unwrap();
    let e = read_columns(&d.join("text.mat"), b',', &want(&["t"])).unwrap_err();
    assert!(e.path == "data.file" && e.message.contains("not a readable MAT file"), "{e}");
}

#[test]
fn a_mat_signal_drives_an_experiment_exactly_as_the_same_points_do() {
    let base = "[experiment]\nname = \"m\"\nt_end = 0.5\n[plant]\ntype = \"mass\"\nm = 1.0\n\
                [friction]\nmodel = \"viscous\"\nsigma2 = 0.3\n[output]\ninterval = 0.01\n";
    let file = fixture("columns.mat");
    let mat = format!(
        "{base}[input]\ntype = \"data\"\nfile = \"{}\"\nt = \"t\"\ncolumn = \"M(:,2)\"\n",
        file.display()
    );
    let a = Experiment::from_toml(&mat).unwrap().run().unwrap();
    let points: Vec<String> =
        (0..12).map(|i| format!("[{}, {}]", 0.1 * i as f64, 2.0 * (0.1 * i as f64))).collect();
    let pwl = format!("{base}[input]\ntype = \"pwl\"\npoints = [{}]\n", points.join(", "));
    let b = Experiment::from_toml(&pwl).unwrap().run().unwrap();
    assert!(a.status.is_success());
    assert_eq!(a.column("x").unwrap(), b.column("x").unwrap());
}

#[test]
fn a_fit_reads_its_data_from_a_mat_file() {
    let src = format!(
        "[fit]\nname = \"m\"\nmode = \"static\"\n[data]\nfile = \"{}\"\ncolumns = {{ t = \"t\", v = \"x\", f = \"M(:,3)\" }}\nfit = [0.0, 1.1]\n\
         [[model]]\nlabel = \"viscous\"\nfriction = {{ model = \"viscous\", sigma2 = 1.0 }}\n",
        fixture("compressed.mat").display()
    );
    let fit = stiction::identify::Fit::from_toml(&src, std::path::Path::new(".")).unwrap();
    assert_eq!(fit.data.rows_read, 12);
    assert_eq!(fit.data.get("f").unwrap()[4], 3.0 * (0.1 * 4.0));
}
