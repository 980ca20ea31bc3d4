//! Flags that take a real number within a range: one parser, so every such flag states its
//! range the same way (whole numbers use clap's own ranged parsers).

/// A value parser for a finite number from `min` to `max`, both included.
pub fn number_in(
    min: f64,
    max: f64,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |text| {
        let value: f64 = text
            .parse()
            .map_err(|_| format!("`{text}` is not a number"))?;
        if value.is_finite() && (min..=max).contains(&value) {
            Ok(value)
        } else {
            Err(format!(
                "{value} is outside the accepted range {min} to {max}"
            ))
        }
    }
}
