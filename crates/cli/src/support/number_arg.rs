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

/// A value parser for a size in bytes: a whole number, optionally with a binary unit
/// (`512`, `64KiB`, `200MiB`, `4GiB`; `K`, `M`, `G` mean the same), at least 1.
pub fn byte_size(text: &str) -> Result<u64, String> {
    let trimmed = text.trim();
    let split = trimmed
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(trimmed.len());
    let (digits, unit) = trimmed.split_at(split);
    let shift = match unit.trim() {
        "" | "B" => 0,
        "K" | "KiB" => 10,
        "M" | "MiB" => 20,
        "G" | "GiB" => 30,
        "T" | "TiB" => 40,
        _ => {
            return Err(format!(
                "`{text}` is not a size: write bytes, or N KiB, MiB, GiB"
            ));
        }
    };
    let value: u64 = digits
        .parse()
        .map_err(|_| format!("`{text}` is not a size: write bytes, or N KiB, MiB, GiB"))?;
    let bytes = value
        .checked_mul(1 << shift)
        .ok_or_else(|| format!("`{text}` is too large a size"))?;
    if bytes == 0 {
        return Err("the size must be at least 1 byte".into());
    }
    Ok(bytes)
}

/// The largest seed: the experiment database stores seeds as SQLite's signed 64-bit
/// integers, so every command keeps to the seeds it can store.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// A value parser for a seed: a whole number from 0 to [`MAX_SEED`].
pub fn seed(text: &str) -> Result<u64, String> {
    let value: u64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a seed: a whole number from 0 to {MAX_SEED}"))?;
    if value > MAX_SEED {
        return Err(format!(
            "{value} is above {MAX_SEED} (2^63 - 1), the largest seed the database stores"
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_with_binary_units() {
        assert_eq!(byte_size("512"), Ok(512));
        assert_eq!(byte_size("64KiB"), Ok(64 << 10));
        assert_eq!(byte_size("200 MiB"), Ok(200 << 20));
        assert_eq!(byte_size("4G"), Ok(4 << 30));
        for bad in ["", "0", "-1", "1.5GiB", "4 gallons", "99999999999999TiB"] {
            assert!(byte_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn seeds_stop_at_the_largest_the_database_stores() {
        assert_eq!(seed("0"), Ok(0));
        assert_eq!(seed("9223372036854775807"), Ok(MAX_SEED));
        let error = seed("9223372036854775808").unwrap_err();
        assert!(error.contains("above 9223372036854775807"), "{error}");
        assert!(seed("18446744073709551615").is_err());
        assert!(seed("-1").is_err());
    }
}
