//! Identification: fit friction models (or whole experiments) to measured data.
//!
//! A fit file has `[fit]` (mode, optimiser), `[data]` (the measurement: file, column map,
//! scales, windows; [`data`]) and one or more `[[model]]`s. Three modes share one engine —
//! a residual vector ([`lm::Problem`]) minimised by bounded Levenberg–Marquardt
//! ([`lm::minimise`]) and judged by the same statistics and verdict ([`stats`]):
//!
//! * `static` — steady sliding pairs `(v, F)` against `F_ss(v)` ([`static_fit`]);
//! * `prescribed` — the measured motion drives the contact, the model's force is fitted to the
//!   measured force ([`prescribed`]);
//! * `simulation` — a whole experiment is simulated and one of its columns fitted
//!   ([`simulated`]); any numeric parameter is freed by its path;
//! * `lugre_recipe` — the LuGre two-stage recipe ([`recipe`]).
//!
//! A simulation fit can start from an inverse-dynamics (equation-error) fit ([`inverse`]).
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fits/tribometer_models.toml");
//! let fit = stiction::identify::Fit::from_file(path)?;
//! assert_eq!(fit.file.model.len(), 4);
//! # Ok::<(), stiction::SpecError>(())
//! ```

mod damped;
pub mod data;
mod differences;
pub mod differentiate;
mod driver;
mod failures;
mod fit;
pub mod free;
pub mod hac;
pub mod inverse;
mod jump;
pub mod lm;
pub mod noise_floor;
pub mod prescribed;
pub mod problem;
pub mod recipe;
pub mod reparam;
pub mod result;
mod setup;
pub mod simulated;
pub mod spec;
pub mod static_fit;
pub mod stats;
pub mod whiteness;

pub use fit::Fit;
pub use result::{FitReport, ModelFit, ParamFit};
pub use spec::{FitFile, Mode};

use crate::scenario::SpecError;

impl Fit {
    /// Fit every model, calling `progress(label, iteration)` after each iteration.
    pub fn run(&self, progress: &mut dyn FnMut(&str, &lm::Progress)) -> Result<FitReport, SpecError> {
        let mut models = Vec::new();
        for (k, m) in self.file.model.iter().enumerate() {
            let at = format!("model[{k}]");
            let mut tick = |p: &lm::Progress| progress(&m.label, p);
            models.push(match self.file.fit.mode {
                Mode::LugreRecipe => recipe::run(self, m, &at, &mut tick)?,
                _ => driver::fit_model(self, m, &at, &mut tick)?,
            });
        }
        Ok(FitReport::new(self, models))
    }
}
