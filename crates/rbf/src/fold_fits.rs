//! A grid search's fits on one fold share work: the fold's datasets, its k-means centres
//! (which depend on the number of centres, not on the width or the ridge) and the hidden
//! layer's design (which depends on the width, not on the ridge). Each is computed once,
//! when first needed, and each fit gives the bits the trainer's own `fit` would.

use crate::dataset::Dataset;
use crate::error::Result;
use crate::fit::ParamGuard;
use crate::grid_base::GridBase;
use crate::hybrid::Clusters;
use crate::network::RbfNetwork;
use crate::output_layer::{Design, OutputProblem};
use crate::validation::{FoldScore, fold_split, score};

/// One fold of a cross-validation and what its fits have computed so far.
pub(crate) struct Fold {
    index: usize,
    train: Dataset,
    test: Dataset,
    /// The centres for a number of centres.
    clusters: Option<(usize, Clusters)>,
    /// The hidden layer for a number of centres and a width scale (its bits).
    layer: Option<((usize, u64), Layer)>,
}

/// A hidden layer and what its output solvers take from the fold's training rows.
struct Layer {
    hidden: RbfNetwork,
    regression: Option<OutputProblem>,
    design: Option<Design>,
}

impl Fold {
    /// The folds of `data` as [`cross_validate`](crate::cross_validate) splits it.
    pub(crate) fn split(data: &Dataset, folds: usize, seed: u64) -> Result<Vec<Fold>> {
        Ok(fold_split(data.len(), folds, seed)?
            .into_iter()
            .enumerate()
            .map(|(index, (train, test))| Fold {
                index,
                train: data.subset(&train),
                test: data.subset(&test),
                clusters: None,
                layer: None,
            })
            .collect())
    }

    /// `trainer` fitted on the training rows and scored on the held-out ones. Its width
    /// rule is not the validated one, which fits networks of its own.
    pub(crate) fn score(&mut self, trainer: &GridBase) -> Result<FoldScore> {
        let net = self.fit(trainer)?;
        score(&net, &self.test, self.index)
    }

    fn fit(&mut self, trainer: &GridBase) -> Result<RbfNetwork> {
        // The checks each trainer's `fit` makes, in its order.
        let (layer_params, logistic) = match trainer {
            GridBase::Hybrid(h) => {
                let checked = h.check()?;
                let what = format!("hybrid training with {} centres", h.centres);
                self.train.check_for_fit(h.centres, &what)?;
                (checked, None)
            }
            GridBase::Logistic(l) => {
                let checked = l.check()?;
                checked.check_data(&self.train)?;
                (l.hidden.check()?, Some(checked))
            }
        };
        let params = trainer.hidden();
        let centres = params.centres;
        if self.clusters.as_ref().is_none_or(|(m, _)| *m != centres) {
            self.clusters = Some((centres, layer_params.clusters(&self.train)));
            self.layer = None;
        }
        let key = (centres, params.width_scale.to_bits());
        if self.layer.as_ref().is_none_or(|(k, _)| *k != key) {
            let (_, clusters) = self.clusters.as_ref().expect("clustered above");
            let hidden = layer_params.hidden_layer(clusters, self.train.n_outputs())?;
            let layer = Layer {
                hidden,
                regression: None,
                design: None,
            };
            self.layer = Some((key, layer));
        }
        let (_, layer) = self.layer.as_mut().expect("made above");
        match logistic {
            None => layer.regression.get_or_insert_default().solve(
                &layer.hidden,
                &self.train,
                params.ridge,
                params.solver,
            ),
            Some(logistic) => {
                let design = layer
                    .design
                    .get_or_insert_with(|| Design::new(&layer.hidden, &self.train));
                logistic.fit_output(&layer.hidden, design, &self.train)
            }
        }
    }
}
