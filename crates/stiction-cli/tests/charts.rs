//! Chart files from the CLI: the shipped charts, shards that merge bit-identically into the
//! unsharded result, and results independent of the thread count.

mod common;
use common::*;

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
