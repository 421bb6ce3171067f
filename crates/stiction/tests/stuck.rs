//! `[analysis.stuck]` against a closed form: a unit mass with Coulomb friction (Fc 0.8 N,
//! Fs 1 N) under a held force 0.5 N (stuck), 2 N from t = 2 s (slides, a = 1.2 m/s²), 0 from
//! t = 3 s (decelerates at 0.8 m/s², v(3) = 1.2 m/s): it sticks again at t = 4.5 s at
//! x = 0.6 + 1.2·1.5 − 0.4·1.5² = 1.5 m and stays (|u| = 0 < Fs) until t_end = 6 s.

use stiction::analyses::StuckResult;
use stiction::Experiment;

#[test]
fn stuck_intervals_match_the_closed_form() {
    let d = std::env::temp_dir().join(format!("stiction-stuck-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("u.csv"), "t,u\n0,0.5\n2,2.0\n3,0.0\n").unwrap();
    let exp = r#"
[experiment]
name = "stuck"
t_end = 6.0
[plant]
type = "mass"
m = 1.0
[friction]
model = "coulomb"
fc = 0.8
fs = 1.0
[input]
type = "data"
file = "u.csv"
column = "u"
interpolation = "zoh"
[solver]
rtol = 1e-10
atol = 1e-12
[analysis.stuck]
"#;
    std::fs::write(d.join("stuck.toml"), exp).unwrap();
    let r = Experiment::from_file(d.join("stuck.toml")).unwrap().run().unwrap();
    assert!(r.status.is_success());
    let s = r.analysis.get::<StuckResult>().expect("stuck result");
    assert_eq!(s.count, 2, "{s:?}");
    assert!(s.starts_stuck && s.ends_stuck);
    let want = [[0.0, 2.0], [4.5, 6.0]];
    for (got, want) in s.intervals.iter().zip(want) {
        assert!((got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9, "{got:?} vs {want:?}");
    }
    assert!(
        (s.total_s - 3.5).abs() < 1e-9
            && (s.longest_s - 2.0).abs() < 1e-9
            && (s.fraction - 3.5 / 6.0).abs() < 1e-9
    );
    assert!((s.final_x - 1.5).abs() < 1e-9, "{}", s.final_x);
    // min_duration drops the shorter interval
    let r = Experiment::from_file(d.join("stuck.toml"))
        .unwrap()
        .with("analysis.stuck.min_duration", 1.8)
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(r.analysis.get::<StuckResult>().unwrap().count, 1);
    // a model without true stick is refused by name
    let e = Experiment::from_file(d.join("stuck.toml"))
        .unwrap()
        .with("friction", toml::Value::Table(toml::from_str("model = \"lugre\"").unwrap()))
        .unwrap()
        .run()
        .unwrap_err();
    assert!(e.to_string().contains("no true stick"), "{e}");
}
