//! Running one built run: the simulation with the analyses' probes, then the analyses, into
//! a [`RunResult`].

use super::analyses::{Analyses, BaseRun, Job};
use super::result::{
    Column, EventSummary, FrictionInfo, Quantity, RunResult, RunStats, SolverInfo, SCHEMA_VERSION,
};
use crate::analysis::crossings::{Crossings, Probe};
use crate::core::units::unit_of;
use crate::scenario::Scenario;
use crate::sim::{Event, EventLog, Flow, MemoryRecorder, Recorder, Simulator, Tee};

/// Most events kept in a result's list (all are counted).
const EVENTS_KEPT: usize = 100_000;

/// One run, built and checked: the system and its prepared analyses.
pub struct Run {
    /// The system, initial state, span, options and names.
    pub scenario: Scenario,
    /// The analyses requested for it.
    pub analyses: Vec<Box<dyn Job>>,
}

/// A run simulated and not yet analysed ([`Run::simulate`], then [`Run::analyse`]).
pub struct Simulated {
    started: std::time::Instant,
    report: crate::sim::Report,
    crossings: Vec<Vec<crate::analysis::crossings::Crossing>>,
    log: EventLog,
}

/// Drops samples before `t_start` (`output.t_start`); events pass.
struct Window<'a> {
    t_start: f64,
    inner: &'a mut dyn Recorder,
}

impl Recorder for Window<'_> {
    fn begin(&mut self, s: &[String], o: &[String]) {
        self.inner.begin(s, o)
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        if t < self.t_start {
            return Flow::Continue;
        }
        self.inner.sample(t, x, y)
    }
    fn event(&mut self, e: &Event) -> Flow {
        self.inner.event(e)
    }
}

impl Run {
    /// Run label.
    pub fn label(&self) -> &str {
        &self.scenario.label
    }

    /// Simulate, pushing samples to `rec` (e.g. files), and compute the analyses. The
    /// result's columns carry names and units but no values: they went to `rec`.
    pub fn execute(&mut self, rec: &mut dyn Recorder) -> RunResult {
        let simulated = self.simulate(rec);
        self.analyse(simulated)
    }

    /// The first half of [`Run::execute`]: the simulation, samples to `rec`, with the probes
    /// the analyses asked for. Between the halves `rec` is free (e.g. to draw its figures
    /// while the analyses run).
    pub fn simulate(&mut self, rec: &mut dyn Recorder) -> Simulated {
        let started = std::time::Instant::now();
        let sc = &mut self.scenario;
        let probes: Vec<Probe> = self.analyses.iter().flat_map(|j| j.probes().iter().copied()).collect();
        let mut log = EventLog::new(EVENTS_KEPT);
        let mut window = Window { t_start: sc.output.t_start.unwrap_or(f64::NEG_INFINITY), inner: rec };
        let sim = Simulator::new(sc.options.clone());
        let (t0, t_end, x0) = (sc.t0, sc.t_end, sc.x0.clone());
        let mut tee = Tee(vec![&mut log, &mut window]);
        let (report, crossings) = if probes.is_empty() {
            (sim.run_with(sc.system.as_mut(), t0, &x0, t_end, &mut tee), Vec::new())
        } else {
            let mut cx = Crossings::with_probes(sc.system.as_mut(), probes);
            let report = sim.run_with(&mut cx, t0, &x0, t_end, &mut tee);
            (report, cx.log)
        };
        drop(tee);
        Simulated { started, report, crossings, log }
    }

    /// The second half of [`Run::execute`]: the analyses of a finished simulation of this
    /// run, into its result (`stats.wall_s` counts from the simulation's start).
    pub fn analyse(&self, simulated: Simulated) -> RunResult {
        let Simulated { started, report, crossings, log } = simulated;
        let sc = &self.scenario;
        let mut k = 0;
        let mut entries = Vec::with_capacity(self.analyses.len());
        for job in &self.analyses {
            let n = job.probes().len();
            entries.push(job.evaluate(&BaseRun {
                scenario: sc,
                report: &report,
                crossings: &crossings[k..k + n],
                events: &log.events,
                event_count: log.count,
            }));
            k += n;
        }
        let st = &report.stats;
        let o = &sc.options;
        RunResult {
            schema_version: SCHEMA_VERSION,
            stiction_version: env!("CARGO_PKG_VERSION"),
            experiment: sc.name.clone(),
            run: sc.label.clone(),
            description: sc.description.clone(),
            source: sc.source.clone(),
            status: report.status.clone(),
            t0: sc.t0,
            t_end: sc.t_end,
            t_reached: report.t,
            final_state: report.x.clone(),
            final_state_names: sc.system.state_names(),
            solver: SolverInfo {
                method: o.method.name(),
                rtol: o.tol.rtol,
                atol: o.tol.atol,
                h: o.h,
                fixed_step: o.fixed_step,
            },
            stats: RunStats {
                accepted_steps: st.accepted,
                rejected_steps: st.rejected,
                rhs_evaluations: st.rhs_evals,
                jacobians: st.jacobians,
                lu_factorizations: st.factorizations,
                wall_s: started.elapsed().as_secs_f64(),
            },
            friction: FrictionInfo {
                model: sc.friction_name.clone(),
                parameters: sc
                    .friction_params
                    .iter()
                    .map(|(n, v, u)| (n.clone(), Quantity { value: *v, unit: u }))
                    .collect(),
            },
            spec: sc.spec.clone(),
            warnings: sc.warnings.clone(),
            events: EventSummary::new(log.count, &log.kinds, &log.events),
            analysis: Analyses(entries),
            columns: crate::sim::column_names(&sc.system.state_names(), &sc.system.output_names())
                .into_iter()
                .map(|name| Column { unit: unit_of(name, sc.units), name: name.into(), values: Vec::new() })
                .collect(),
            files: Vec::new(),
        }
    }

    /// Simulate keeping the trajectory in memory (as `output.interval` / `times` /
    /// `t_start` say), and compute the analyses.
    pub fn run(&mut self) -> RunResult {
        let mut mem = MemoryRecorder::default();
        let mut r = self.execute(&mut mem);
        let sol = mem.sol;
        let mut values = std::iter::once(sol.t).chain(sol.x).chain(sol.y);
        for c in &mut r.columns {
            c.values = values.next().unwrap_or_default();
        }
        r
    }
}
