//! The ability set C of Section 3: named unitary abilities c_1..c_n and, for the
//! weighted-sum reading of eqs. (1)-(4), the value of each.

use crate::error::{Error, Result};
use crate::range::{Range, check_all};

/// The named unitary abilities a team reasons about (for soccer: speed, ball control,
/// shooting, ...; the names are data). Every requirement and ability matrix has one
/// column per ability, in this order.
#[derive(Debug, Clone, PartialEq)]
pub struct AbilitySet {
    names: Vec<String>,
    values: Vec<f64>,
}

impl AbilitySet {
    /// An ability set from unique names; every ability's value c_j is 1.
    pub fn new<S: Into<String>>(names: impl IntoIterator<Item = S>) -> Result<Self> {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        for (k, name) in names.iter().enumerate() {
            if names[..k].contains(name) {
                return Err(Error::DuplicateName {
                    kind: "ability",
                    name: name.clone(),
                });
            }
        }
        let values = vec![1.0; names.len()];
        Ok(Self { names, values })
    }

    /// The same set with the values c_j used by the weighted-sum qualification, one per
    /// ability, finite and `>= 0`.
    pub fn with_values(mut self, values: &[f64]) -> Result<Self> {
        if values.len() != self.names.len() {
            return Err(Error::MatrixSize {
                place: "ability values".to_owned(),
                rows: 1,
                cols: self.names.len(),
                found: values.len(),
            });
        }
        check_all(values, Range::Weight, |k| {
            format!("value of ability \"{}\"", self.names[k])
        })?;
        self.values = values.to_vec();
        Ok(self)
    }

    /// Number of abilities n.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The names, in column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The values c_j, in column order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The column of the ability called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicate_ability_names_are_rejected() {
        assert!(AbilitySet::new(["speed", "speed"]).is_err());
    }

    #[test]
    fn negative_ability_value_is_rejected() {
        let set = AbilitySet::new(["speed", "kick"]).unwrap();
        assert!(matches!(
            set.with_values(&[1.0, -2.0]),
            Err(Error::Negative { .. })
        ));
    }
}
