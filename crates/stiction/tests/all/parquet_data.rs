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

#[test]
fn a_study_writes_its_table_as_parquet_beside_the_csv() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let d = std::env::temp_dir().join(format!("stiction-parquet-study-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let base = format!("{}/../../experiments/coulomb_oscillator.toml", env!("CARGO_MANIFEST_DIR"));
    let study = format!(
        "[study]\nname = \"pq\"\nbase = \"{base}\"\nmetrics = [\"final.x\", \"t_reached\"]\n\
         [[axis]]\npath = \"plant.m\"\nvalues = [1.0, 2.0, 3.0]\n[output]\nformats = [\"parquet\"]\n"
    );
    std::fs::write(d.join("pq.toml"), study).unwrap();
    let st = stiction::experiment::study::Study::load(&d.join("pq.toml")).unwrap();
    let files = stiction::report::study::sweep(&st, &d.join("out"), None, false).unwrap();
    let pq = files.iter().find(|f| f.extension().is_some_and(|e| e == "parquet")).expect("parquet written");
    let csv = std::fs::read_to_string(d.join("out/pq.csv")).unwrap();
    let rows: Vec<Vec<String>> =
        csv.lines().skip(1).map(|l| l.split(',').map(String::from).collect()).collect();
    let reader =
        ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(pq).unwrap()).unwrap().build().unwrap();
    let batch = reader.into_iter().next().unwrap().unwrap();
    assert_eq!(batch.num_rows(), 3);
    use arrow_array::cast::AsArray;
    let fx = batch.column_by_name("final.x").unwrap().as_primitive::<arrow_array::types::Float64Type>();
    let status = batch.column_by_name("status").unwrap().as_string::<i32>();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(fx.value(i), r[2].parse::<f64>().unwrap());
        assert_eq!(status.value(i), r.last().unwrap());
    }
    // the CSV header carries the units; Parquet keeps bare names with the unit as metadata
    assert_eq!(csv.lines().next().unwrap(), "index,plant.m [kg],final.x [m],t_reached [s],status");
    let schema = batch.schema();
    assert_eq!(schema.field_with_name("plant.m").unwrap().metadata()["unit"], "kg");
    assert_eq!(schema.field_with_name("final.x").unwrap().metadata()["unit"], "m");
    let index = batch.column_by_name("index").unwrap().as_primitive::<arrow_array::types::Int64Type>();
    assert_eq!((0..3).map(|i| index.value(i)).collect::<Vec<_>>(), [0, 1, 2]);
}

#[test]
fn a_streamed_study_gives_the_rows_of_the_whole_run_in_order_chunk_by_chunk() {
    let d = std::env::temp_dir().join(format!("stiction-study-chunks-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let base = format!("{}/../../experiments/coulomb_oscillator.toml", env!("CARGO_MANIFEST_DIR"));
    let study = format!(
        "[study]\nname = \"ch\"\nbase = \"{base}\"\nmetrics = [\"final.x\"]\n\
         [set]\n\"experiment.t_end\" = 1.0\n\
         [[axis]]\npath = \"plant.m\"\nfrom = 1.0\nto = 3.0\nn = 70\n"
    );
    std::fs::write(d.join("ch.toml"), study).unwrap();
    let st = stiction::experiment::study::Study::load(&d.join("ch.toml")).unwrap();
    let whole = st.run(None, || ());
    let mut chunks = Vec::new();
    let done: Result<(), ()> = st.run_chunked(
        None,
        16,
        || (),
        |c| {
            chunks.push(c);
            Ok(())
        },
    );
    done.unwrap();
    assert_eq!(chunks.iter().map(Vec::len).collect::<Vec<_>>(), [16, 16, 16, 16, 6]);
    let streamed: Vec<_> = chunks.into_iter().flatten().collect();
    assert_eq!(streamed.len(), 70);
    for (a, b) in whole.iter().zip(&streamed) {
        assert_eq!((a.index, &a.x, &a.status), (b.index, &b.x, &b.status));
        assert_eq!(format!("{:?}", a.metrics), format!("{:?}", b.metrics));
    }
    // a sink's error ends the sweep and is returned
    let mut calls = 0;
    let stopped = st.run_chunked(
        None,
        16,
        || (),
        |_| {
            calls += 1;
            Err("disk full")
        },
    );
    assert_eq!((stopped, calls), (Err("disk full"), 1));
}

#[test]
fn a_chart_table_in_parquet_has_integer_index_class_and_samples_and_units() {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float64Type, Int64Type};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let d = std::env::temp_dir().join(format!("stiction-parquet-chart-{}", std::process::id()));
    let src =
        std::fs::read_to_string(format!("{}/../../charts/ts_kp_friction.toml", env!("CARGO_MANIFEST_DIR")))
            .unwrap();
    let src = src.replace("plots = [\"png\"]", "plots = []\nformats = [\"parquet\"]");
    let src = small_grid(&src);
    let chart = stiction::scenario::chart::Chart::parse(&src).unwrap();
    stiction::report::chart::sweep(&chart, &d, None, false).unwrap();
    let name = &chart.spec.chart.name;
    let reader = ParquetRecordBatchReaderBuilder::try_new(
        std::fs::File::open(d.join(format!("{name}.parquet"))).unwrap(),
    )
    .unwrap()
    .build()
    .unwrap();
    let batch = reader.into_iter().next().unwrap().unwrap();
    let schema = batch.schema();
    assert_eq!(schema.field_with_name("ts").unwrap().metadata()["unit"], "s");
    assert_eq!(schema.field_with_name("critical_amplitude").unwrap().metadata()["unit"], "m");
    let csv = std::fs::read_to_string(d.join(format!("{name}.csv"))).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |c: &str| head.iter().position(|h| stiction::scenario::data_file::header_is(h, c)).unwrap();
    let (index, class, samples) = (
        batch.column_by_name("index").unwrap().as_primitive::<Int64Type>(),
        batch.column_by_name("class").unwrap().as_primitive::<Int64Type>(),
        batch.column_by_name("samples").unwrap().as_primitive::<Int64Type>(),
    );
    let ts = batch.column_by_name("ts").unwrap().as_primitive::<Float64Type>();
    for (i, l) in csv.lines().skip(1).take(batch.num_rows()).enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(index.value(i).to_string(), f[0]);
        assert_eq!(class.value(i).to_string(), f[at("class")]);
        assert_eq!(samples.value(i).to_string(), f[at("samples")]);
        assert_eq!(ts.value(i), f[at("ts")].parse::<f64>().unwrap());
    }
}

/// The shipped chart on a 6 x 5 grid (a quick one).
fn small_grid(src: &str) -> String {
    let (x, y) = ("n = 120 }", "n = 120, log");
    assert!(src.contains(x) && src.contains(y), "the shipped chart's grid changed");
    src.replacen(x, "n = 6 }", 1).replacen(y, "n = 5, log", 1)
}
