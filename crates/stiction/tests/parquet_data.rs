//! Parquet data files (feature `parquet`): a fit reads its `[data]` and an experiment its
//! `input.type = "data"` from Parquet exactly as from CSV.

use stiction::identify::Fit;
use stiction::report::parquet_out::write_table;

#[test]
fn a_static_fit_from_parquet_equals_the_fit_from_csv() {
    let d = std::env::temp_dir().join(format!("stiction-parquet-data-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let v: Vec<f64> =
        (0..40).map(|k| (if k % 2 == 0 { 1.0 } else { -1.0 }) * 0.01 * (1.0 + k as f64)).collect();
    let f: Vec<f64> = v.iter().map(|v| 0.8 * v.signum() + 3.0 * v + 0.01 * (v * 1e4).sin()).collect();
    let t: Vec<f64> = (0..40).map(|k| k as f64).collect();
    write_table(
        &d.join("pairs.parquet"),
        &["t".into(), "v".into(), "F".into()],
        vec![t.clone(), v.clone(), f.clone()],
    )
    .unwrap();
    let mut csv = String::from("t,v,F\n");
    for i in 0..40 {
        csv += &format!("{},{:e},{:e}\n", t[i], v[i], f[i]);
    }
    std::fs::write(d.join("pairs.csv"), csv).unwrap();
    let fit = |file: &str| {
        let src = format!(
            "[fit]\nname = \"p\"\nmode = \"static\"\n[data]\nfile = \"{file}\"\ncolumns = {{ t = \"t\", v = \"v\", f = \"F\" }}\nfit = [0.0, 39.0]\n\
             [[model]]\nlabel = \"cv\"\nfriction = {{ model = \"coulomb_viscous\", fc = 0.5, fs = 2.0, sigma2 = 1.0 }}\n"
        );
        Fit::from_toml(&src, &d).and_then(|f| f.run(&mut |_, _| {}))
    };
    let a = fit("pairs.parquet").unwrap();
    let b = fit("pairs.csv").unwrap();
    for (p, q) in a.models[0].parameters.iter().zip(&b.models[0].parameters) {
        assert_eq!(p.value, q.value, "{}", p.path);
    }
    assert_eq!(a.data.rows_read, 40);
    // a missing column lists the file's columns
    let e = Fit::from_toml(
        "[fit]\nname = \"p\"\nmode = \"static\"\n[data]\nfile = \"pairs.parquet\"\ncolumns = { t = \"t\", v = \"vel\", f = \"F\" }\nfit = [0.0, 39.0]\n[[model]]\nlabel = \"cv\"\nfriction = { model = \"coulomb_viscous\" }\n",
        &d,
    )
    .unwrap_err();
    assert!(e.path == "data.columns.v" && e.message.contains("`t`, `v`, `F`"), "{e}");
}
