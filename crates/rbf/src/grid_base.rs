//! The trainer a grid search varies: hybrid regression or logistic classification, with
//! its centres, width scale and ridge set for each combination.

use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::Result;
use crate::fit::Fit;
use crate::hybrid::HybridParams;
use crate::logistic::LogisticParams;
use crate::network::RbfNetwork;

/// Which trainer a grid search varies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridBase {
    /// Hybrid regression; the grid overrides `centres`, `width_scale` and `ridge`.
    Hybrid(HybridParams),
    /// Logistic classification; the grid overrides those fields of its hidden layer.
    Logistic(LogisticParams),
}

impl GridBase {
    pub(crate) fn with(&self, centres: usize, width_scale: f64, ridge: f64) -> GridBase {
        let set = |h: &HybridParams| HybridParams {
            centres,
            width_scale,
            ridge,
            ..h.clone()
        };
        match self {
            GridBase::Hybrid(h) => GridBase::Hybrid(set(h)),
            GridBase::Logistic(l) => GridBase::Logistic(LogisticParams {
                hidden: set(&l.hidden),
                ..l.clone()
            }),
        }
    }

    /// The hidden-layer parameters.
    pub fn hidden(&self) -> &HybridParams {
        match self {
            GridBase::Hybrid(h) => h,
            GridBase::Logistic(l) => &l.hidden,
        }
    }
}

impl Fit for GridBase {
    fn fit(&self, data: &Dataset) -> Result<RbfNetwork> {
        match self {
            GridBase::Hybrid(h) => Fit::fit(h, data),
            GridBase::Logistic(l) => Fit::fit(l, data),
        }
    }
}
