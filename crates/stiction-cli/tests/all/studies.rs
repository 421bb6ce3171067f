//! Study files from the CLI: any experiment over any of its parameters, sweeps, shards and
//! merges, and the shipped studies checked against the closed forms (charts: `charts.rs`).

use crate::common;
use common::*;
use stiction::scenario::data_file::header_is;

fn study_file(dir: &std::path::Path, name: &str, axis: &str) -> std::path::PathBuf {
    let base = format!("{}/../../experiments/coulomb_oscillator.toml", env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        "[study]\nname = \"{name}\"\nbase = \"{base}\"\n\
         metrics = [\"final.x\", \"events.count\", \"status\"]\n[set]\n\"output.interval\" = 1.0\n{axis}\n"
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn stiction_ok(args: &[&str]) -> std::process::Output {
    let o = stiction(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

#[test]
fn studies_sweep_any_parameter_merge_bit_identically_and_refuse_foreign_shards() {
    let d = temp_dir("study");
    // Coulomb oscillator over the static friction level; fs < fc is refused per point (a row
    // with its status, not an abort)
    let f = study_file(&d, "osc_fs", "[[axis]]\npath = \"friction.fs\"\nvalues = [0.9, 1.0, 1.2, 2.0, 5.0]");
    let fs = f.to_str().unwrap();
    let (whole, sharded) = (d.join("whole"), d.join("sharded"));
    stiction_ok(&["sweep", fs, "--out", whole.to_str().unwrap(), "--quiet"]);
    for k in ["1/2", "2/2"] {
        stiction_ok(&["sweep", fs, "--out", sharded.to_str().unwrap(), "--quiet", "--shard", k]);
    }
    stiction_ok(&["merge", fs, "--out", sharded.to_str().unwrap()]);
    let a = std::fs::read_to_string(whole.join("osc_fs.csv")).unwrap();
    assert_eq!(a, std::fs::read_to_string(sharded.join("osc_fs.csv")).unwrap(), "merge = one run");
    let t = csv_text_rows(&a);
    assert_eq!(t.len(), 5);
    assert!(t[0].ends_with(",spec_error"), "fs = 0.9 < fc: {}", t[0]);
    assert!(t[1..].iter().all(|r| r.ends_with(",success")), "{a}");
    // the mass sticks at the first extreme (x0 - k 2Fc/k_spring, alternating) inside
    // |x| <= Fs/k_spring: -0.0625 for Fs up to 2.5 N, -0.5625 for Fs = 5 N (k_spring 8 N/m)
    let final_x: Vec<f64> = t[1..].iter().map(|r| r.split(',').nth(2).unwrap().parse().unwrap()).collect();
    for (x, want) in final_x.iter().zip([-0.0625, -0.0625, -0.0625, -0.5625]) {
        assert!((x - want).abs() < 1e-9, "final x {x} vs {want}");
    }
    let s = summary(&whole, "osc_fs");
    assert_eq!(s["failed"], 1);
    assert!(s["hash"].as_str().unwrap().len() == 16);
    // a shard of another study (same name, other grid) is refused
    let other = d.join("other");
    std::fs::create_dir_all(&other).unwrap();
    let g =
        study_file(&other, "osc_fs", "[[axis]]\npath = \"friction.fs\"\nvalues = [1.0, 1.1, 1.2, 2.0, 5.0]");
    for k in ["1/2", "2/2"] {
        stiction_ok(&[
            "sweep",
            g.to_str().unwrap(),
            "--out",
            sharded.to_str().unwrap(),
            "--quiet",
            "--shard",
            k,
        ]);
    }
    let o = stiction(&["merge", fs, "--out", sharded.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("another study"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // a shard whose axis values were edited (NaN) is refused even with the right hash
    for k in ["1/2", "2/2"] {
        stiction_ok(&["sweep", fs, "--out", sharded.to_str().unwrap(), "--quiet", "--shard", k]);
    }
    let p = sharded.join("osc_fs.shard-1-of-2.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let bent = text.replacen("\n0,0.9,", "\n0,NaN,", 1);
    assert_ne!(bent, text, "the first row's axis value was edited");
    std::fs::write(&p, bent).unwrap();
    let o = stiction(&["merge", fs, "--out", sharded.to_str().unwrap()]);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("not a point of this study"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn csv_text_rows(text: &str) -> Vec<String> {
    text.lines().skip(1).map(String::from).collect()
}

#[test]
fn shipped_studies_run_and_a_two_axis_study_draws_heat_maps() {
    let d = temp_dir("shipped-study");
    let f = format!("{}/../../studies/lugre_rig_vp.toml", env!("CARGO_MANIFEST_DIR"));
    stiction_ok(&["sweep", &f, "--out", d.to_str().unwrap(), "--quiet"]);
    assert_png(&d, "lugre_rig_vp-metrics.png");
    let text = std::fs::read_to_string(d.join("lugre_rig_vp.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| -> Vec<f64> {
        let i = head.iter().position(|h| header_is(h, name)).unwrap();
        text.lines().skip(1).map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect()
    };
    let (vp, period) = (col("plant.vp"), col("analysis.period.period_s"));
    // at the paper's vp = 0.1 m/s the steady period is 6.3627 s (the base experiment's)
    let k = vp.iter().position(|&v| (v - 0.1).abs() < 0.02).unwrap();
    assert!(period[k].is_finite() && period[k] > 5.0 && period[k] < 8.0, "{}", period[k]);
    // stick-slip disappears at high pulling velocity: no period there
    assert!(period.last().unwrap().is_nan(), "{period:?}");
    let g = study_file(&d, "osc_grid", "[[axis]]\npath = \"plant.m\"\nvalues = [1.0, 2.0]\n[[axis]]\npath = \"friction.fc\"\nvalues = [0.5, 1.0]\n[output]\nplots = [\"png\"]");
    stiction_ok(&["sweep", g.to_str().unwrap(), "--out", d.to_str().unwrap(), "--quiet"]);
    assert_png(&d, "osc_grid-final-x.png");
    assert_png(&d, "osc_grid-status.png");
}

#[test]
fn chart_merge_refuses_shards_of_another_drive_and_edited_rows() {
    // regression: merge accepted shards computed on another grid, with another drive, or with
    // a NaN `ts` row
    let d = temp_dir("chart-foreign");
    let text = |f: f64| {
        format!(
            "[chart]\nname = \"small\"\nkind = \"friction\"\n[drive]\nm = 1.0\nc = 0.1\nf = {f}\n\
             [grid]\nx = {{ param = \"ts\", from = 0.01, to = 0.1, n = 4 }}\ny = {{ param = \"kp\", from = 1.0, to = 10.0, n = 3 }}\n"
        )
    };
    let (a, b) = (d.join("a.toml"), d.join("b.toml"));
    std::fs::write(&a, text(0.05)).unwrap();
    std::fs::write(&b, text(0.07)).unwrap();
    let out = d.join("out");
    let (a, b, o) = (a.to_str().unwrap(), b.to_str().unwrap(), out.to_str().unwrap());
    stiction_ok(&["sweep", a, "--out", o, "--quiet", "--shard", "1/2"]);
    stiction_ok(&["sweep", b, "--out", o, "--quiet", "--shard", "2/2"]);
    let r = stiction(&["merge", a, "--out", o]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&r.stderr).contains("another chart"),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    stiction_ok(&["sweep", a, "--out", o, "--quiet", "--shard", "2/2"]);
    stiction_ok(&["merge", a, "--out", o]);
    let p = out.join("small.shard-1-of-2.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let bent = text.replacen("\n0,0.01,", "\n0,NaN,", 1);
    assert_ne!(bent, text, "the first row's axis value was edited");
    std::fs::write(&p, bent).unwrap();
    let r = stiction(&["merge", a, "--out", o]);
    assert!(
        String::from_utf8_lossy(&r.stderr).contains("not a point of this chart"),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
}

#[test]
fn the_sampled_study_through_the_simulator_matches_the_exact_map_chart_point_by_point() {
    let d = temp_dir("sampled-study");
    let f = format!("{}/../../studies/sampled_ts_kp.toml", env!("CARGO_MANIFEST_DIR"));
    stiction_ok(&["sweep", &f, "--out", d.to_str().unwrap(), "--quiet"]);
    // the chart of the same drive and grid, computed by the map alone
    let chart = d.join("same_grid.toml");
    std::fs::write(
        &chart,
        "[chart]\nname = \"same_grid\"\nkind = \"friction\"\n[drive]\nm = 1.0\nc = 0.1\nf = 0.05\n[grid]\n\
         x = { param = \"ts\", from = 0.005, to = 0.2, n = 12 }\ny = { param = \"kp\", from = 0.2, to = 40.0, n = 12, log = true }\n\
         [classify]\nx0 = 0.1\nsamples = 4000\nblowup = 100.0\n",
    )
    .unwrap();
    stiction_ok(&["sweep", chart.to_str().unwrap(), "--out", d.to_str().unwrap(), "--quiet"]);
    let c = csv(&d, "same_grid");
    let text = std::fs::read_to_string(d.join("sampled_ts_kp.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let at = |name: &str| head.iter().position(|h| header_is(h, name)).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 144);
    let (mut settled, mut diverged) = (0, 0);
    for (k, r) in rows.iter().enumerate() {
        let (ts, kp): (f64, f64) =
            (r[at("sampling.ts")].parse().unwrap(), r[at("controller.kp")].parse().unwrap());
        assert_eq!((ts, kp), (c.col("ts")[k], c.col("kp")[k]), "same grid point");
        let class = ["settled", "bounded", "diverged"][c.col("class")[k] as usize];
        assert_eq!(r[at("analysis.sampled_map.class")], class, "point {k} (ts {ts}, kp {kp})");
        let rho: f64 = r[at("analysis.sampled_map.spectral_radius")].parse().unwrap();
        assert!((rho - c.col("spectral_radius")[k]).abs() < 1e-12);
        if r[at("analysis.sampled_map.settles_within_run")].parse::<f64>() == Ok(1.0) {
            // the general simulator rests where the exact map does
            let (map, sim): (f64, f64) = (
                r[at("analysis.sampled_map.rest_x")].parse().unwrap(),
                r[at("analysis.sampled_map.simulated_x")].parse().unwrap(),
            );
            assert!((map - sim).abs() < 1e-9, "point {k}: map {map} vs simulator {sim}");
            settled += 1;
        }
        diverged += usize::from(class == "diverged");
    }
    assert!(settled > 50 && diverged > 20, "both regions: {settled} settled, {diverged} diverged");
    assert_png(&d, "sampled_ts_kp-analysis-sampled_map-class.png");
}

#[test]
fn the_status_metric_is_the_status_name() {
    let d = temp_dir("status-metric");
    let f = study_file(&d, "osc_status", "[[axis]]\npath = \"solver.max_steps\"\nvalues = [3.0, 1e6]");
    let text = std::fs::read_to_string(&f).unwrap().replace("\"final.x\", ", "\"status\", ");
    std::fs::write(&f, text).unwrap();
    stiction_ok(&["sweep", f.to_str().unwrap(), "--out", d.to_str().unwrap(), "--quiet"]);
    let csv = std::fs::read_to_string(d.join("osc_status.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(rows[0].contains(",max_steps,") && rows[0].ends_with(",max_steps"), "{csv}");
    assert!(rows[1].contains(",success,") && rows[1].ends_with(",success"), "{csv}");
}

#[test]
fn the_pd_coulomb_rest_set_lies_in_the_closed_form_dead_zone() {
    // every start comes to rest within |x - r| <= Fc/Kp = 0.15 m (r = 1); one shard of 12
    let d = temp_dir("rest-set");
    let f = format!("{}/../../studies/pd_coulomb_rest_set.toml", env!("CARGO_MANIFEST_DIR"));
    stiction_ok(&["sweep", &f, "--out", d.to_str().unwrap(), "--quiet", "--shard", "5/12"]);
    let text = std::fs::read_to_string(d.join("pd_coulomb_rest_set.shard-5-of-12.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| -> Vec<f64> {
        let i = head.iter().position(|h| header_is(h, name)).unwrap();
        text.lines().skip(1).map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect()
    };
    let (x, stuck) = (col("analysis.stuck.final_x"), col("analysis.stuck.ends_stuck"));
    assert!(x.len() >= 80, "{} points", x.len());
    for (x, s) in x.iter().zip(&stuck) {
        assert!(*s == 1.0 && (x - 1.0).abs() <= 0.15 + 1e-9, "rest at {x} (stuck {s})");
    }
    // and the rest positions spread over the dead zone, not one point
    let (lo, hi) = x.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(hi - lo > 0.2, "spread {lo}..{hi}");
}

#[test]
fn the_lugre_rig_map_shows_stick_slip_beside_linearly_stable_sliding() {
    let d = temp_dir("k-vp");
    let f = format!("{}/../../studies/lugre_rig_k_vp.toml", env!("CARGO_MANIFEST_DIR"));
    stiction_ok(&["sweep", &f, "--out", d.to_str().unwrap(), "--quiet"]);
    let text = std::fs::read_to_string(d.join("lugre_rig_k_vp.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| -> Vec<f64> {
        let i = head.iter().position(|h| header_is(h, name)).unwrap();
        text.lines().skip(1).map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect()
    };
    for h in ["plant.vp [m/s]", "analysis.period.period_s [s]", "analysis.sliding_stability.stable [-]"] {
        assert!(head.contains(&h), "{h} in {head:?}");
    }
    let (vp, period, stable) =
        (col("plant.vp"), col("analysis.period.period_s"), col("analysis.sliding_stability.stable"));
    assert_eq!(vp.len(), 120);
    // the linear analysis destabilises sliding only on the Stribeck slope (vp near vs = 1 mm/s)
    for (v, s) in vp.iter().zip(&stable) {
        assert!(*s == 1.0 || *v < 3e-3, "unstable sliding at vp = {v}");
    }
    assert!(stable.contains(&0.0), "some unstable points near vs");
    // at the fastest pull the rig slides: no cycle, stable
    for ((v, p), s) in vp.iter().zip(&period).zip(&stable) {
        if *v > 0.4 {
            assert!(p.is_nan() && *s == 1.0, "vp {v}: period {p}, stable {s}");
        }
    }
    // stick-slip from rest where sliding is linearly stable: the cycle coexists with it
    let both = period.iter().zip(&stable).filter(|(p, s)| p.is_finite() && **s == 1.0).count();
    assert!(both >= 30, "{both} points of coexistence");
    assert_png(&d, "lugre_rig_k_vp-analysis-sliding_stability-stable.png");
}

#[test]
fn the_lugre_rig_over_mass_and_pull_matches_the_closed_form_damping_of_sliding() {
    let d = temp_dir("m-vp");
    let f = format!("{}/../../studies/lugre_rig_m_vp.toml", env!("CARGO_MANIFEST_DIR"));
    stiction_ok(&["sweep", &f, "--out", d.to_str().unwrap(), "--quiet"]);
    let text = std::fs::read_to_string(d.join("lugre_rig_m_vp.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| -> Vec<f64> {
        let i = head.iter().position(|h| header_is(h, name)).unwrap();
        text.lines().skip(1).map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect()
    };
    let (m, vp) = (col("plant.m"), col("plant.vp"));
    let (period, re) = (col("analysis.period.period_s"), col("analysis.sliding_stability.max_real"));
    assert_eq!(m.len(), 9 * 12);
    // Table I: sliding at vp is the spring-mass mode damped by σ2 + F_ss'(vp) (the bristle
    // mode is ~1e5 times faster): Re λ = −(σ2 + F_ss'(vp))/(2m) while it is underdamped
    let (s2, fc, fs, vs) = (0.4, 1.0, 1.5, 1e-3);
    for k in 0..m.len() {
        let r = vp[k] / vs;
        let slope = (fs - fc) * (-r * r).exp() * (-2.0 * vp[k] / (vs * vs));
        let c = s2 + slope;
        if c > 0.0 && c * c < 4.0 * 2.0 * m[k] {
            let want = -c / (2.0 * m[k]);
            assert!((re[k] - want).abs() < 1e-3 * want.abs(), "m {} vp {}: {} vs {want}", m[k], vp[k], re[k]);
        } else if c < 0.0 {
            assert!(re[k] > 0.0, "m {} vp {}: unstable on the Stribeck slope, got {}", m[k], vp[k], re[k]);
        }
    }
    // stick-slip at moderate pull for every mass, slower for a heavier mass
    for v in vp.iter().filter(|v| **v > 8e-3 && **v < 0.1) {
        let row: Vec<(f64, f64)> = (0..m.len()).filter(|k| vp[*k] == *v).map(|k| (m[k], period[k])).collect();
        assert!(row.iter().all(|(_, p)| p.is_finite()), "vp {v}: {row:?}");
        assert!(row.windows(2).all(|w| w[1].1 > w[0].1), "period rises with m at vp {v}: {row:?}");
    }
    assert_png(&d, "lugre_rig_m_vp-analysis-period-period_s.png");
}
