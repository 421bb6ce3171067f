//! `input.type = "data"`: a measured signal from a CSV file, relative to the experiment file,
//! linear or held between samples; the same run as the equivalent `pwl` input.

use stiction::Experiment;

const BASE: &str = r#"
[experiment]
name = "d"
t_end = 3.0
[plant]
type = "mass"
m = 1.0
[friction]
model = "coulomb"
fc = 0.5
fs = 0.6
[output]
interval = 0.01
"#;

fn setup(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-data-input-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("force.csv"), "time,F,F_mN\n0,0,0\n0.5,0.8,800\n1.5,-0.9,-900\n2.5,0.7,700\n")
        .unwrap();
    d
}

#[test]
fn a_data_input_runs_exactly_as_the_same_pwl_points() {
    let d = setup("pwl");
    let data =
        format!("{BASE}[input]\ntype = \"data\"\nfile = \"force.csv\"\nt = \"time\"\ncolumn = \"F\"\n");
    std::fs::write(d.join("exp.toml"), &data).unwrap();
    // from another working directory: the file is found beside the experiment
    let a = Experiment::from_file(d.join("exp.toml")).unwrap().run().unwrap();
    let pwl =
        format!("{BASE}[input]\ntype = \"pwl\"\npoints = [[0, 0], [0.5, 0.8], [1.5, -0.9], [2.5, 0.7]]\n");
    let b = Experiment::from_toml(&pwl).unwrap().run().unwrap();
    assert!(a.status.is_success());
    assert_eq!(a.column("x").unwrap(), b.column("x").unwrap());
    assert_eq!(a.column("u").unwrap(), b.column("u").unwrap());
    // the same signal in mN with scale 1e-3: equal to round-off
    std::fs::write(d.join("exp_mn.toml"), data.replace("column = \"F\"", "column = \"F_mN\"\nscale = 1e-3"))
        .unwrap();
    let c = Experiment::from_file(d.join("exp_mn.toml")).unwrap().run().unwrap();
    for (p, q) in c.column("x").unwrap().iter().zip(b.column("x").unwrap()) {
        assert!((p - q).abs() <= 1e-12 * q.abs().max(1e-3), "{p} vs {q}");
    }
}

#[test]
fn zoh_holds_each_sample_and_errors_name_the_field() {
    let d = setup("zoh");
    let data = format!(
        "{BASE}[input]\ntype = \"data\"\nfile = \"force.csv\"\nt = \"time\"\ncolumn = \"F\"\ninterpolation = \"zoh\"\n"
    );
    std::fs::write(d.join("exp.toml"), &data).unwrap();
    let r = Experiment::from_file(d.join("exp.toml")).unwrap().run().unwrap();
    let (t, u) = (r.column("t").unwrap(), r.column("u").unwrap());
    for (t, u) in t.iter().zip(u) {
        let want = if *t < 0.5 {
            0.0
        } else if *t < 1.5 {
            0.8
        } else if *t < 2.5 {
            -0.9
        } else {
            0.7
        };
        assert_eq!(*u, want, "t = {t}");
    }
    std::fs::write(d.join("bad.toml"), data.replace("column = \"F\"", "column = \"G\"")).unwrap();
    let e = Experiment::from_file(d.join("bad.toml")).unwrap().run().unwrap_err();
    assert!(
        e.path == "input.column" && e.message.contains("no column `G`") && e.message.contains("`F_mN`"),
        "{e}"
    );
    std::fs::write(d.join("force2.csv"), "time,F\n0,0\n1,abc\n").unwrap();
    std::fs::write(d.join("bad2.toml"), data.replace("force.csv", "force2.csv")).unwrap();
    let e = Experiment::from_file(d.join("bad2.toml")).unwrap().run().unwrap_err();
    assert!(e.path == "input.column" && e.message.contains("line 3") && e.message.contains("`abc`"), "{e}");
}
