//! Parquet output (feature `parquet`): written by the recorder, read back by the reference
//! reader with the same columns and values as the in-memory solution.

use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use stiction::model::presets::lugre_stick_slip_rig;
use stiction::report::parquet_out::ParquetRecorder;
use stiction::sim::Tee;
use stiction::sim::{MemoryRecorder, Options, Sampling, Simulator};

#[test]
fn parquet_round_trip_matches_the_solution() {
    let path = std::env::temp_dir().join(format!("stiction-pq-{}.parquet", std::process::id()));
    let mut pq = ParquetRecorder::create(&path, stiction::core::units::UnitSystem::Linear).unwrap();
    let mut mem = MemoryRecorder::default();
    let mut sys = lugre_stick_slip_rig();
    let x0 = sys.initial_state(&[0.0, 0.0]);
    let sim = Simulator::new(Options { sampling: Sampling::Interval(0.001), ..Options::default() });
    let rep = sim.run_with(&mut sys, 0.0, &x0, 30.0, &mut Tee(vec![&mut pq, &mut mem]));
    assert!(rep.status.is_success());
    pq.finish().unwrap();
    let file = std::fs::File::open(&path).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file).unwrap().build().unwrap();
    let mut t = Vec::new();
    let mut v = Vec::new();
    let mut names = Vec::new();
    let mut modes = Vec::new();
    let mut meta = Vec::new();
    for batch in reader {
        let b = batch.unwrap();
        names = b.schema().fields().iter().map(|f| f.name().clone()).collect();
        let col = |n: &str| {
            let i = b.schema().index_of(n).unwrap();
            b.column(i).as_any().downcast_ref::<arrow_array::Float64Array>().unwrap().values().to_vec()
        };
        t.extend(col("t"));
        v.extend(col("v"));
        let i = b.schema().index_of("mode").unwrap();
        let m = b.column(i).as_any().downcast_ref::<arrow_array::Int8Array>().expect("mode is Int8");
        modes.extend(m.iter().map(|v| v.unwrap()));
        meta = b.schema().fields().iter().map(|f| f.metadata().clone()).collect();
    }
    assert_eq!(names, ["t", "x", "v", "z", "u", "friction", "f_applied", "mode"]);
    // units and descriptions in the field metadata; the mode code as an integer
    assert_eq!(meta[1]["unit"], "m");
    assert_eq!(meta[5]["unit"], "N");
    assert!(meta[7]["description"].contains("stuck"), "{:?}", meta[7]);
    assert!(modes.iter().all(|m| (-1..=1).contains(m)) && modes.contains(&0) && modes.contains(&1));
    assert_eq!(modes.iter().map(|&m| f64::from(m)).collect::<Vec<_>>(), mem.sol.y[3]);
    assert_eq!(t, mem.sol.t);
    assert_eq!(v, mem.sol.x[1]);
    assert!(t.len() > 3 * 8192, "several row groups");
}
