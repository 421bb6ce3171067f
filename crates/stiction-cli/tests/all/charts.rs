//! Chart files from the CLI: the shipped charts, shards that merge bit-identically into the
//! unsharded result, and results independent of the thread count.

use crate::common;
use common::*;
use stiction::scenario::data_file::header_is;

fn chart(name: &str) -> String {
    format!("{}/../../charts/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn sweep(name: &str, out: &std::path::Path, extra: &[&str], threads: Option<&str>) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_stiction"));
    cmd.args(["sweep", &chart(name), "--out", out.to_str().unwrap(), "--quiet"]).args(extra);
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn every_shipped_chart_runs_and_friction_stabilises_part_of_the_unstable_region() {
    for name in ["ts_kp_friction", "dimensionless_friction", "dimensionless_linear"] {
        let d = temp_dir(&format!("chart-{name}"));
        sweep(name, &d, &[], None);
        assert_png(&d, &format!("{name}-chart.png"));
        let t = csv(&d, name);
        let rho = t.col("spectral_radius");
        assert!(
            rho.iter().any(|&r| r < 1.0) && rho.iter().any(|&r| r > 1.0),
            "{name}: both regions on the chart"
        );
        if name != "dimensionless_linear" {
            let class = t.col("class");
            let rescued = rho.iter().zip(&class).filter(|(r, c)| **r > 1.0 && **c == 0.0).count();
            assert!(rescued > 100, "{name}: friction settles {rescued} linearly unstable points");
            // a linearly stable loop always comes to rest
            assert!(rho.iter().zip(&class).all(|(r, c)| *r >= 1.0 || *c == 0.0), "{name}");
            let s = summary(&d, name);
            assert_eq!(s["points"].as_u64().unwrap() as usize, class.len());
        }
    }
}

#[test]
fn the_critical_initial_conditions_chart_maps_a_bounded_basin_of_rest() {
    let name = "x0_v0_friction";
    let d = temp_dir("chart-x0-v0");
    sweep(name, &d, &[], None);
    assert_png(&d, &format!("{name}-chart.png"));
    let t = csv(&d, name);
    let (x0, v0, class) = (t.col("x0"), t.col("v0"), t.col("class"));
    assert_eq!(class.len(), 100 * 101);
    // every point is linearly unstable; friction settles a bounded set of starts around rest
    assert!(t.col("spectral_radius").iter().all(|&r| r > 1.0));
    let settled: Vec<usize> = (0..class.len()).filter(|&i| class[i] == 0.0).collect();
    assert!(settled.len() > 200 && settled.len() < class.len() / 2, "{}", settled.len());
    let reach = settled.iter().fold(0.0f64, |m, &i| m.max(x0[i].hypot(v0[i] / 10f64.sqrt())));
    assert!(reach < 0.2, "the basin is bounded: {reach}");
    // its boundary on v0 = 0 (row 50) is the at-rest critical amplitude
    let row: Vec<usize> = (0..class.len()).filter(|&i| v0[i] == 0.0).collect();
    assert_eq!(row.len(), 100);
    assert!(class[row[0]] == 0.0 && class[row[99]] == 2.0);
}

#[test]
fn the_asymmetric_friction_chart_is_the_symmetric_one_about_a_shifted_origin() {
    use stiction::analysis::sampled_friction::critical_amplitude;
    use stiction::analysis::sampled_map::SampledDrive;
    let name = "asymmetric_friction";
    let d = temp_dir("chart-asym");
    sweep(name, &d, &[], None);
    assert_png(&d, &format!("{name}-chart.png"));
    let t = csv(&d, name);
    let (fneg, x0, class, crit) = (t.col("f_neg"), t.col("x0"), t.col("class"), t.col("critical_amplitude"));
    assert_eq!(class.len(), 41 * 60);
    let (fp, kp) = (0.05, 10.0);
    let mut columns = 0;
    for i in 0..41 {
        // F = h sgn v + δ: the symmetric drive of level h, its critical amplitude less δ/kp
        let (h, delta) = (0.5 * (fp + fneg[i]), 0.5 * (fp - fneg[i]));
        let sym = SampledDrive { m: 1.0, c: 0.1, f: h, f_neg: None, kp, kd: 0.0, ts: 0.05, delay: 0 };
        let want = critical_amplitude(&sym, 1e-4, 2.0, 4000, 100.0, 40).unwrap() - delta / kp;
        assert!((crit[i] - want).abs() < 1e-9, "F- = {}: {} vs {want}", fneg[i], crit[i]);
        // and the classes of the column switch from settled to not settled there, once
        let col: Vec<usize> = (0..class.len()).filter(|&k| fneg[k] == fneg[i]).collect();
        for &j in &col {
            assert_eq!(x0[j] < want, class[j] == 0.0, "F- = {}, x0 = {}: class {}", fneg[i], x0[j], class[j]);
        }
        columns += usize::from(col.iter().any(|&j| class[j] != 0.0));
    }
    assert!(columns > 30, "the boundary crosses the chart: {columns} columns");
    // a larger backward level lets larger forward starts settle
    assert!(crit[40] > crit[0] + 0.1, "{} vs {}", crit[40], crit[0]);
}

#[test]
fn shards_merge_bit_identically_and_threads_do_not_change_results() {
    let name = "ts_kp_friction";
    let whole = temp_dir("whole");
    sweep(name, &whole, &[], Some("2"));
    let one_thread = temp_dir("one-thread");
    sweep(name, &one_thread, &[], Some("1"));
    let a = std::fs::read(whole.join(format!("{name}.csv"))).unwrap();
    assert_eq!(
        a,
        std::fs::read(one_thread.join(format!("{name}.csv"))).unwrap(),
        "thread count changed the result"
    );
    let sharded = temp_dir("sharded");
    for k in ["1/3", "2/3", "3/3"] {
        sweep(name, &sharded, &["--shard", k], None);
    }
    let o = stiction(&["merge", &chart(name), "--out", sharded.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = std::fs::read(sharded.join(format!("{name}.csv"))).unwrap();
    assert!(a == b, "merged shards differ from the unsharded run");
    assert_png(&sharded, &format!("{name}-chart.png"));
    // the merge writes the JSON summary too, with the class counts of the whole grid
    let merged: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sharded.join(format!("{name}.json"))).unwrap())
            .unwrap();
    let whole_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join(format!("{name}.json"))).unwrap()).unwrap();
    assert_eq!(merged["merged_shards"], 3);
    assert_eq!(merged["classes"], whole_json["classes"]);
    assert_eq!(merged["class_codes"]["2"], "diverged");
    // class codes and sample counts are integers in the CSV
    let text = String::from_utf8(a).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    // every column but the index carries its unit
    assert_eq!(head[0], "index");
    assert!(head.contains(&"class [-]") && head.contains(&"critical_amplitude [m]"), "{head:?}");
    let class = head.iter().position(|c| header_is(c, "class")).unwrap();
    let samples = head.iter().position(|c| header_is(c, "samples")).unwrap();
    for l in text.lines().skip(1).take(50) {
        let f: Vec<&str> = l.split(',').collect();
        assert!(["0", "1", "2"].contains(&f[class]), "class {}", f[class]);
        assert!(f[samples].parse::<u64>().is_ok(), "samples {}", f[samples]);
    }
    // a missing shard is refused
    std::fs::remove_file(sharded.join(format!("{name}.shard-2-of-3.csv"))).unwrap();
    let o = stiction(&["merge", &chart(name), "--out", sharded.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
}

#[test]
fn bad_shards_and_chart_files_are_refused() {
    let d = temp_dir("badshard");
    for bad in ["0/3", "4/3", "x", "1/0"] {
        let o = stiction(&["sweep", &chart("ts_kp_friction"), "--out", d.to_str().unwrap(), "--shard", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
    }
    let f = d.join("c.toml");
    std::fs::write(
        &f,
        std::fs::read_to_string(chart("ts_kp_friction"))
            .unwrap()
            .replace("param = \"ts\"", "param = \"tss\""),
    )
    .unwrap();
    let o = stiction(&["sweep", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("grid.x.param") && err.contains("did you mean `ts`?"), "{err}");
}

/// A grid beyond 1e7 points validates (the rows stream; the limit is 2^26), one beyond 2^26
/// is refused naming it, and a row of 4100 points is drawn at every 3rd point, said in the
/// title, with every point in the table.
#[test]
fn large_grids_validate_and_are_drawn_at_a_stride() {
    let d = temp_dir("bigchart");
    let base = std::fs::read_to_string(chart("ts_kp_friction")).unwrap();
    let grid = |nx: usize, ny: usize| {
        base.replace("n = 120 }\ny", &format!("n = {nx} }}\ny"))
            .replace("n = 120, log", &format!("n = {ny}, log"))
            .replace("samples = 4000", "samples = 20")
    };
    let f = d.join("big.toml");
    let shard = |f: &std::path::Path| {
        stiction(&[
            "sweep",
            f.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "--shard",
            "1/100000",
            "--quiet",
        ])
    };
    std::fs::write(&f, grid(4000, 4000)).unwrap();
    let o = shard(&f);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(&f, grid(8193, 8193)).unwrap();
    let o = shard(&f);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("2^26"), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(&f, grid(4100, 2).replace("plots = [\"png\"]", "plots = [\"svg\"]")).unwrap();
    let o = stiction(&["sweep", f.to_str().unwrap(), "--out", d.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(csv(&d, "ts_kp_friction").col("class").len(), 8200);
    let svg = std::fs::read_to_string(d.join("ts_kp_friction-chart.svg")).unwrap();
    assert!(svg.contains("(drawn on a 1367 x 2 subgrid)"), "title says the stride");
}

#[cfg(feature = "parquet")]
#[test]
fn chart_results_can_be_written_as_parquet() {
    let d = temp_dir("chart-parquet");
    let f = d.join("c.toml");
    let src = std::fs::read_to_string(chart("dimensionless_friction"))
        .unwrap()
        .replace("plots = [\"png\"]", "plots = []\nformats = [\"parquet\"]");
    std::fs::write(&f, src).unwrap();
    let o = stiction(&["sweep", f.to_str().unwrap(), "--out", d.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(d.join("dimensionless_friction.parquet")).unwrap();
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
}
