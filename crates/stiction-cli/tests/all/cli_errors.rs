//! Malformed experiment files: each gives a clear message naming the field, the line, the
//! value and what is allowed, and exit code 2 — never a panic.

use crate::common;
use common::*;

const GOOD: &str = r#"
[experiment]
name = "t"
t_end = 1.0

[plant]
type = "mass"
m = 1.0

[friction]
model = "lugre"
sigma0 = 1e5

[solver]
rtol = 1e-6
"#;

/// Run `validate` and `run` on `content`; both must exit 2 with a message containing every
/// `needle`.
fn refused(tag: &str, content: &[u8], needles: &[&str]) {
    let dir = temp_dir(tag);
    let f = dir.join("bad.toml");
    std::fs::write(&f, content).unwrap();
    for cmd in ["validate", "run"] {
        let o = stiction(
            &[cmd, f.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]
                [..if cmd == "run" { 4 } else { 2 }],
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tag}/{cmd}: exit {:?}, stderr {err}", o.status.code());
        assert!(!err.contains("panicked"), "{tag}: {err}");
        for n in needles {
            assert!(err.contains(n), "{tag}/{cmd}: `{n}` not in: {err}");
        }
    }
}

#[test]
fn the_good_file_is_accepted() {
    let dir = temp_dir("good");
    let f = dir.join("good.toml");
    std::fs::write(&f, GOOD).unwrap();
    let o = stiction(&["validate", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("passivity"), "LuGre warning shown");
}

#[test]
fn continuous_sliding_mode_with_the_karnopp_treatment_is_refused() {
    let relay = GOOD.replace("model = \"lugre\"\nsigma0 = 1e5", "model = \"coulomb\"").replace(
        "[solver]",
        "[treatment]\ntype = \"karnopp\"\ndv = 1e-3\n\n[controller]\ntype = \"relay_smc\"\nk = 1.0\nlambda = 2.0\n\n[solver]",
    );
    refused("relay_karnopp", relay.as_bytes(), &["controller", "Karnopp", "[sampling]"]);
    let motor = GOOD
        .replace("type = \"mass\"\nm = 1.0", "type = \"dc_motor\"\nr = 4.0\nkm = 0.02\nj = 1e-5\nl = 1e-3")
        .replace("[solver]", "[controller]\ntype = \"relay_smc\"\nk = 12.0\nlambda = 20.0\n\n[solver]");
    refused("relay_inductance", motor.as_bytes(), &["controller", "inductance", "[sampling]"]);
}

#[test]
fn clamping_under_compensation_with_saturation_is_run_with_a_warning() {
    let dir = temp_dir("clamp_comp");
    let f = dir.join("c.toml");
    let base = GOOD.replace(
        "[solver]",
        "[controller]\ntype = \"pid\"\nkp = 10.0\nki = 20.0\nkd = 3.0\nanti_windup = \"clamping\"\n\n[actuator]\nsaturation = 1.0\n\n[solver]",
    );
    let compensated =
        base.replace("[solver]", "[compensation]\ntype = \"lugre_observer\"\nk = 10.0\n\n[solver]");
    for (content, warned) in [(base, false), (compensated, true)] {
        std::fs::write(&f, content).unwrap();
        let o = stiction(&["validate", f.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(String::from_utf8_lossy(&o.stdout).contains("event_chatter"), warned);
    }
}

#[test]
fn wrong_type_names_line_and_type() {
    refused(
        "type",
        GOOD.replace("t_end = 1.0", "t_end = \"ten\"").as_bytes(),
        &["experiment.t_end", "line 4", "invalid type", "string"],
    );
}

#[test]
fn unknown_key_suggests_the_right_one() {
    refused(
        "key",
        GOOD.replace("rtol = 1e-6", "rtoll = 1e-6").as_bytes(),
        &["line 15", "unknown field `rtoll`", "did you mean `rtol`?"],
    );
}

#[test]
fn misspelt_friction_parameter_names_path_line_and_suggestion() {
    refused(
        "param",
        GOOD.replace("sigma0 = 1e5", "sigm0 = 1e5").as_bytes(),
        &["friction.sigm0", "line 12", "did you mean `sigma0`?"],
    );
}

#[test]
fn unknown_model_lists_the_known_ones() {
    refused(
        "model",
        GOOD.replace("\"lugre\"", "\"lugr\"").as_bytes(),
        &[
            "friction.model",
            "line 11",
            "unknown friction model `lugr`",
            "coulomb",
            "gms",
            "did you mean `lugre`?",
        ],
    );
}

#[test]
fn out_of_range_value_names_field_value_and_range() {
    refused(
        "range",
        GOOD.replace("sigma0 = 1e5", "sigma0 = -1").as_bytes(),
        &["friction.sigma0", "line 12", "-1", "(0, inf)", "N/m"],
    );
    refused(
        "relation",
        GOOD.replace("model = \"lugre\"\nsigma0 = 1e5", "model = \"stribeck\"\nfs = 0.5").as_bytes(),
        &["friction.fs", "0.5", "fs >= fc"],
    );
    refused("plant", GOOD.replace("m = 1.0", "m = 0.0").as_bytes(), &["plant.m", "line 8", "(0, inf)"]);
    refused(
        "tend",
        GOOD.replace("t_end = 1.0", "t_end = -1.0").as_bytes(),
        &["experiment.t_end", "must exceed"],
    );
    refused("rtol", GOOD.replace("rtol = 1e-6", "rtol = 0").as_bytes(), &["solver.rtol", "line 15"]);
}

#[test]
fn an_output_interval_that_would_fill_the_disk_is_refused() {
    refused(
        "rows",
        format!("{GOOD}\n[output]\ninterval = 1e-12\n").as_bytes(),
        &["output.interval", "rows", "1e9"],
    );
}

#[test]
fn sizes_that_would_exhaust_memory_are_refused() {
    let gms = GOOD.replace("model = \"lugre\"\nsigma0 = 1e5", "model = \"gms\"\nelements = 1000000000");
    refused("elements", gms.as_bytes(), &["friction.elements", "1000000000"]);
    let ctrl = format!(
        "{GOOD}\n[controller]\ntype = \"pid\"\nkp = 1.0\n\n[sampling]\nts = 0.001\ndelay = 1000000000\n"
    );
    refused("delay", ctrl.as_bytes(), &["sampling.delay"]);
    let pwm = format!(
        "{GOOD}\n[controller]\ntype = \"pid\"\nkp = 1.0\n\n[actuator]\nsaturation = 1.0\npwm_levels = 0\n"
    );
    refused("pwm", pwm.as_bytes(), &["actuator.pwm_levels"]);
}

#[test]
fn unknown_method_and_tag_suggest() {
    refused("method", format!("{GOOD}method = \"ros34\"\n").as_bytes(), &["solver.method", "ros34pw2"]);
    refused(
        "tag",
        GOOD.replace("\"mass\"", "\"mas\"").as_bytes(),
        &["unknown variant `mas`", "did you mean `mass`?"],
    );
}

#[test]
fn truncated_empty_and_binary_files_are_refused() {
    refused("truncated", &GOOD.as_bytes()[..GOOD.find("model").unwrap() + 9], &["line"]);
    refused("empty", b"", &["empty"]);
    refused("blank", b"  \n\n", &["empty"]);
    refused("binary", &[0x89, b'P', b'N', b'G', 0, 0xff, 0xfe, 0x00, 0x13], &["not UTF-8"]);
    refused("garbage", b"\x01\x02 = = [[[", &["line 1"]);
    refused(
        "missing",
        GOOD.replace("[plant]\ntype = \"mass\"\nm = 1.0\n", "").as_bytes(),
        &["missing field `plant`"],
    );
}

#[test]
fn a_missing_file_is_bad_input() {
    let o = stiction(&["run", "/nonexistent/x.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot read"));
}

#[test]
fn new_writes_a_starter_that_runs() {
    let dir = temp_dir("new");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["new", "starter"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success());
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["run", "starter.toml", "--quiet", "--out", "o"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_png(&dir.join("o"), "starter-timeseries.png");
    // and refuses to overwrite
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["new", "starter"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_numerical_failure_exits_with_1() {
    // explicit Euler far beyond its stability limit on the stiff LuGre bristle: non-finite.
    let bad = GOOD.replace(
        "[solver]\nrtol = 1e-6",
        "[solver]\nmethod = \"euler\"\nh = 0.01\n\n[input]\ntype = \"constant\"\nvalue = 2.0",
    );
    let dir = temp_dir("nonfinite");
    let f = dir.join("nf.toml");
    std::fs::write(&f, bad).unwrap();
    let o = stiction(&["run", f.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&dir.join("o"), "t");
    assert_eq!(s["status"]["name"], "non_finite_state");
}

#[test]
fn set_overrides_a_value_and_is_validated_like_the_file() {
    let dir = temp_dir("set");
    let f = dir.join("g.toml");
    std::fs::write(&f, GOOD).unwrap();
    let out = dir.join("o");
    let o = stiction(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "friction.fs=2.5",
        "--set",
        "experiment.t_end=0.5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&out, "t");
    assert_eq!(s["friction"]["parameters"]["fs"]["value"], 2.5);
    assert_eq!(s["t_end"], 0.5);
    let o = stiction(&["validate", f.to_str().unwrap(), "--set", "friction.sigma0=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("friction.sigma0"));
    let o = stiction(&["validate", f.to_str().unwrap(), "--set", "nonsense"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("section.key=value"));
}

#[test]
fn names_that_would_write_outside_the_output_folder_are_refused() {
    let d = temp_dir("escape");
    let src = std::fs::read_to_string(experiment("coulomb_oscillator")).unwrap();
    for (bad, what) in [("../escaped", "name"), ("/tmp/abs", "name"), ("", "name"), (".hidden", "name")] {
        let f = d.join("e.toml");
        std::fs::write(&f, src.replace("name = \"coulomb_oscillator\"", &format!("name = \"{bad}\"")))
            .unwrap();
        let out = d.join("out");
        let runs = [
            vec!["validate", f.to_str().unwrap()],
            vec!["run", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"],
        ];
        for args in runs {
            let verb = args[0];
            let o = stiction(&args);
            assert_eq!(o.status.code(), Some(2), "{verb} {bad:?}");
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                err.contains("experiment.") && err.contains(what) && err.contains("plain file name"),
                "{err}"
            );
        }
    }
    assert!(!d.join("escaped.csv").exists() && !std::path::Path::new("/tmp/abs.csv").exists());
    // two variants of one name would overwrite each other's files
    let f = d.join("dup.toml");
    std::fs::write(&f, format!("{src}\n[[variant]]\nname = \"a\"\n[[variant]]\nname = \"a\"\n")).unwrap();
    let o = stiction(&["validate", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("variant[1].name"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["new", "../evil"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!d.join("../evil.toml").exists());
}

#[test]
fn an_output_folder_that_cannot_be_written_has_its_own_exit_code() {
    let d = temp_dir("outfile");
    let file = d.join("not-a-folder");
    std::fs::write(&file, "x").unwrap();
    for args in [
        vec!["run", &experiment("coulomb_oscillator"), "--out"],
        vec![
            "sweep",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../charts/dimensionless_linear.toml"),
            "--out",
        ],
    ] {
        let mut a: Vec<&str> = args.iter().map(|s| s.as_ref()).collect();
        a.extend([file.to_str().unwrap(), "--quiet"]);
        let o = stiction(&a);
        assert_eq!(o.status.code(), Some(3), "{a:?}: {}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.starts_with("error: writing results:") && err.lines().count() == 1, "{err}");
    }
}

#[test]
fn oversized_input_files_are_refused_without_reading_them_to_the_end() {
    // /dev/zero never ends: the reader stops one byte past the 16 MiB cap
    for cmd in ["validate", "run", "fit"] {
        let o = stiction(&[cmd, "/dev/zero"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("larger than 16 MiB"), "{cmd}: {err}");
    }
    let big = temp_dir("big").join("big.toml");
    let mut text = GOOD.to_string();
    text.push_str(&format!("# {}\n", "x".repeat(17 << 20)));
    std::fs::write(&big, text).unwrap();
    let o = stiction(&["validate", big.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("larger than 16 MiB"), "{o:?}");
}

#[test]
fn non_numbers_and_bad_assignments_are_named_as_such() {
    let dir = temp_dir("nan");
    let f = dir.join("nan.toml");
    std::fs::write(&f, GOOD.replace("sigma0 = 1e5", "sigma0 = nan")).unwrap();
    let o = stiction(&["validate", f.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2)
            && err.contains("friction.sigma0")
            && err.contains("NaN is not a finite number"),
        "{err}"
    );
    std::fs::write(&f, GOOD).unwrap();
    for (set, needles) in [
        ("friction.fs=abc", vec!["--set friction.fs=abc", "expected a number or an array"]),
        ("friction.fs=1=2", vec!["--set friction.fs=1=2", "expected a number"]),
        ("frction.fs=1", vec!["--set frction.fs=1", "unknown field `frction`", "did you mean `friction`"]),
        ("friction.fs=inf", vec!["friction.fs", "inf is not a finite number"]),
    ] {
        let o = stiction(&["validate", f.to_str().unwrap(), "--set", set]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{set}: {err}");
        assert!(!err.contains("untagged") && !err.contains("line 5"), "{set}: {err}");
        for n in needles {
            assert!(err.contains(n), "{set}: `{n}` not in {err}");
        }
    }
}

#[test]
fn a_duplicated_table_or_key_is_named_and_a_nan_bristle_state_is_bad_input() {
    let dup_table = format!("{GOOD}\n[plant]\nm = 2.0\n");
    refused("dup-table", dup_table.as_bytes(), &["duplicate table `[plant]`", "first at line 6"]);
    let dup_key = GOOD.replace("m = 1.0", "m = 1.0\nm = 2.0");
    refused("dup-key", dup_key.as_bytes(), &["duplicate key `m`", "line 9"]);
    let nan_z = format!("{GOOD}\n[initial]\nz = [nan]\n");
    refused("nan-z", nan_z.as_bytes(), &["initial.z[0]", "NaN is not a finite number"]);
}

/// `validate`'s stdout on GOOD with `extra` appended and `--set` assignments.
fn validate_out(tag: &str, extra: &str, set: &[&str]) -> String {
    let dir = temp_dir(tag);
    let f = dir.join("w.toml");
    std::fs::write(&f, format!("{GOOD}\n{extra}")).unwrap();
    let mut args = vec!["validate", f.to_str().unwrap()];
    for s in set {
        args.extend(["--set", s]);
    }
    let o = stiction(&args);
    assert!(o.status.success(), "{tag}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn runs_that_are_valid_but_probably_meant_otherwise_are_warned_about() {
    let sampled = "[controller]\ntype = \"pid\"\nkp = 1.0\n[reference]\ntype = \"step\"\nafter = 1.0\n[sampling]\nts = 2.0\n";
    let out = validate_out("ts-long", sampled, &[]);
    assert!(out.contains("sampling.ts = 2 s is not shorter than the run"), "{out}");
    let out = validate_out("delay-long", sampled, &["sampling.ts=0.1", "sampling.delay=10"]);
    assert!(out.contains("sampling.delay = 10 samples"), "{out}");
    let out = validate_out("delay-short", sampled, &["sampling.ts=0.1", "sampling.delay=2"]);
    assert!(!out.contains("not shorter than the run"), "{out}");
    let out = validate_out("huge-sigma0", "", &["friction.sigma0=1e300"]);
    assert!(out.contains("friction.sigma0 = 1e300 [N/m] is outside"), "{out}");
    let out = validate_out("normal-sigma0", "", &[]);
    assert!(!out.contains("is outside"), "{out}");
}

#[test]
fn the_passivity_note_is_said_once_per_run_command_and_kept_in_every_json() {
    let dir = temp_dir("passivity-once");
    let f = dir.join("p.toml");
    let variants =
        "[output]\nformats = [\"json\"]\nplots = []\n[[variant]]\nname = \"b\"\nsolver = { rtol = 1e-7 }\n";
    std::fs::write(&f, format!("{GOOD}\n{}", variants.replace("[solver]", ""))).unwrap();
    let out_dir = dir.join("out");
    let o = stiction(&["run", f.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(out.matches("not passive").count(), 1, "{out}");
    assert!(out.contains("paper's own Table I") && !out.contains("fails for"), "{out}");
    for name in ["t.json", "t-b.json"] {
        let j = std::fs::read_to_string(out_dir.join(name)).unwrap();
        assert!(j.contains("not passive"), "{name}: {j}");
    }
}
