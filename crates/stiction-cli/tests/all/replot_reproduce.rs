//! `stiction plot` (re-plot a saved table) and `stiction reproduce` (every shipped file, an
//! index of its figures and numbers).

use crate::common;
use common::*;

#[test]
fn plot_redraws_a_run_and_a_table_with_gaps_and_names_bad_columns() {
    let d = run_experiment("lugre_stick_slip");
    let csv = d.join("lugre_stick_slip.csv");
    let fig = d.join("again.png");
    // columns by their bare names although the header says `x [m]`; two panels, one overlaid
    let o = stiction(&[
        "plot",
        csv.to_str().unwrap(),
        "--y",
        "x,friction",
        "--y",
        "v",
        "--out",
        fig.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_png(&d, "again.png");
    // default: every numeric column beside the first, written beside the data
    let o = stiction(&["plot", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_png(&d, "lugre_stick_slip-plot.png");
    // a table whose cells may have no value (a study's NaN metric) is drawn with the gap
    let table = d.join("table.csv");
    std::fs::write(
        &table,
        "kp,period_s,status\n1,2.5,success\n2,nan,max_steps\n4,1.25,success\n8,0.6,success\n",
    )
    .unwrap();
    let o = stiction(&["plot", table.to_str().unwrap(), "--logx", "--logy"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(d.join("table-plot.png").exists());
    for (args, needles) in [
        (vec!["--y", "xx"], vec!["--y xx", "no such column", "x [m]"]),
        (vec!["--x", "tt"], vec!["--x tt", "did you mean"]),
        (vec!["--out", "fig.jpg"], vec![".png or .svg"]),
    ] {
        let mut a = vec!["plot", csv.to_str().unwrap()];
        a.extend(args);
        let o = stiction(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{a:?}: `{n}` not in {err}");
        }
    }
}

#[test]
fn reproduce_runs_the_shipped_files_and_indexes_every_figure_with_its_numbers() {
    let root = temp_dir("reproduce-root");
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (dir, name) in [
        ("experiments", "lugre_breakaway"),
        ("experiments", "coulomb_oscillator"),
        ("charts", "ts_kp_friction"),
    ] {
        std::fs::create_dir_all(root.join(dir)).unwrap();
        std::fs::copy(
            repo.join(dir).join(format!("{name}.toml")),
            root.join(dir).join(format!("{name}.toml")),
        )
        .unwrap();
    }
    let out = root.join("out");
    let o =
        stiction(&["reproduce", "--from", root.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let index = std::fs::read_to_string(out.join("index.md")).unwrap();
    // the paper's Fig. 4 as a figure, and the numbers it shows (the break-away at 1 N/s)
    assert!(index.contains("](experiments/lugre_breakaway/lugre_breakaway-summary.png)"), "{index}");
    assert!(index.contains("breakaway.applied_force = 1.46073"), "{index}");
    assert!(index.contains("Canudas de Wit"), "the source is named");
    assert!(index.contains("classes.settled = "), "the chart's class counts");
    // every figure linked exists
    let mut links = 0;
    for part in index.split("](").skip(1) {
        let link = &part[..part.find(')').unwrap()];
        assert!(out.join(link).exists(), "{link} linked but missing");
        links += 1;
    }
    assert!(links >= 5, "{links} figures");
    // a file that cannot be run is reported, the others still are: exit 1
    std::fs::write(
        root.join("experiments/broken.toml"),
        "[experiment]\nname = \"broken\"\n[plant]\ntype = \"mas\"\n",
    )
    .unwrap();
    let o = stiction(&[
        "reproduce",
        "--from",
        root.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--only",
        "broken,coulomb_oscillator",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let index = std::fs::read_to_string(out.join("index.md")).unwrap();
    assert!(index.contains("### broken") && index.contains("**failed**"), "{index}");
    assert!(index.contains("coulomb_oscillator-timeseries.png"), "{index}");
    // nothing to reproduce is bad input
    let o = stiction(&["reproduce", "--from", out.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no shipped files"));
}

#[test]
fn plot_draws_the_vectors_and_matrix_columns_of_a_mat_file() {
    let d = temp_dir("plot-mat");
    let mat = format!("{}/../stiction/tests/data/mat/compressed.mat", env!("CARGO_MANIFEST_DIR"));
    let fig = d.join("mat.png");
    let o =
        stiction(&["plot", &mat, "--x", "t", "--y", "x,M(:,2)", "--y", "k", "--out", fig.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_png(&d, "mat.png");
    // a column it does not hold is named, with the file's columns
    let o = stiction(&["plot", &mat, "--y", "M(:,9)", "--out", fig.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("M(:,9)") && err.contains("M(:,3)"), "{err}");
}
