//! The paper's regression under every [`PaperVariant`] on one collection, scored on the
//! same evaluation scenarios beside random angles (`hymas shoot variants`): the gap between
//! `rbf-paper` and the paper's 74.7%, measured one open choice at a time.

use hymas_team::shooting::{PaperVariant, Training};
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::experiments::{
    ExperimentConfig, Outcome, PolicyReport, Progress, Scoring, collect_step, policy_report, step,
};
use crate::policies::{RandomPolicy, ShotPolicy, fit_paper};
use crate::protocol::{Split, outcome_pairs};
use crate::report::{PairedDifference, Rate, mcnemar_paired, paired_difference};
use crate::store::Store;

/// What `variants` runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantsOptions {
    /// The run seed.
    pub seed: u64,
    /// Collection trials (the paper's 1000).
    pub collect_trials: u64,
    /// Trials each variant is scored on.
    pub eval_trials: u64,
    /// Which scenarios they are: [`Split::Evaluation`], fresh ones, or
    /// [`Split::Collection`], whose first `collect_trials` are the very scenarios (turns
    /// and camera noise included) the networks learned from, and where random angles
    /// replay the collection.
    pub scenarios: Split,
    /// Rates are also given over the first this many evaluation trials (the paper's 300).
    pub first: u64,
    /// The variants to score; [`PaperVariant::Paper`], the reference, is always scored.
    pub variants: Vec<PaperVariant>,
}

impl Default for VariantsOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            collect_trials: 1000,
            eval_trials: 3000,
            scenarios: Split::Evaluation,
            first: 300,
            variants: PaperVariant::ALL.to_vec(),
        }
    }
}

/// One variant's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantReport {
    /// The variant.
    pub variant: PaperVariant,
    /// How its network was chosen.
    pub training: Training,
    /// Its evaluation.
    #[serde(flatten)]
    pub policy: PolicyReport,
    /// Its rate minus [`PaperVariant::Paper`]'s, trial by trial.
    pub against_paper: PairedDifference,
    /// McNemar's exact p of it against [`PaperVariant::Paper`].
    pub mcnemar_p: f64,
    /// Its rate minus random angles', trial by trial.
    pub over_random: PairedDifference,
}

/// Everything `variants` measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantsReport {
    /// The run seed.
    pub seed: u64,
    /// The scenarios every variant was scored on.
    pub scenarios: Split,
    /// The random-angle collection every variant learns from.
    pub collection: Rate,
    /// Its experiment id.
    pub collection_experiment: i64,
    /// Random angles on the same scenarios.
    pub random: PolicyReport,
    /// Each variant, [`PaperVariant::Paper`] first.
    pub variants: Vec<VariantReport>,
}

/// Collects once, trains the paper's regression as each variant says and scores it on the
/// scenarios `options` names, storing every experiment in `store`.
pub fn paper_variants(
    store: &mut Store,
    config: &ExperimentConfig,
    options: &VariantsOptions,
    progress: &dyn Progress,
) -> Result<VariantsReport> {
    let arena = config.arena()?;
    let collection = collect_step(
        store,
        config,
        options.seed,
        options.collect_trials,
        progress,
    )?;
    let scoring = Scoring {
        config,
        arena: &arena,
        split: options.scenarios,
        seed: options.seed,
        trials: options.eval_trials,
    };
    let mut variants = vec![PaperVariant::Paper];
    variants.extend(
        options
            .variants
            .iter()
            .filter(|v| **v != PaperVariant::Paper),
    );
    let mut models = Vec::new();
    for &variant in &variants {
        models.push(step(progress, &format!("training {variant}"), 1, || {
            fit_paper(&collection.trials, variant, options.seed)
        })?);
    }
    // Random and every variant on the same scenarios, each set up once for all.
    let mut policies: Vec<&dyn ShotPolicy> = vec![&RandomPolicy];
    policies.extend(models.iter().map(|(model, _)| model as &dyn ShotPolicy));
    let mut outcomes = scoring.run_all(store, &policies, progress)?.into_iter();
    let random = outcomes.next().expect("random was scored");
    let scored: Vec<(PaperVariant, Training, Outcome)> = variants
        .into_iter()
        .zip(models)
        .zip(outcomes)
        .map(|((variant, (_, training)), outcome)| (variant, training, outcome))
        .collect();
    let reference = &scored[0].2.trials;
    let variants = scored
        .iter()
        .map(|(variant, training, outcome)| VariantReport {
            variant: *variant,
            training: training.clone(),
            policy: policy_report(&outcome.trials, options.first, outcome.id),
            against_paper: paired_difference(outcome_pairs(&outcome.trials, reference)),
            mcnemar_p: mcnemar_paired(outcome_pairs(&outcome.trials, reference)),
            over_random: paired_difference(outcome_pairs(&outcome.trials, &random.trials)),
        })
        .collect();
    Ok(VariantsReport {
        seed: options.seed,
        scenarios: options.scenarios,
        collection: collection.rate(),
        collection_experiment: collection.id,
        random: policy_report(&random.trials, options.first, random.id),
        variants,
    })
}
