//! Text sizes and the number format of every label in the pictures.

/// Height of tick labels, legends and axis titles (pixels).
pub const LABEL_SIZE: f32 = 22.0;
/// Height of a picture's title line (pixels).
pub const TITLE_SIZE: f32 = 30.0;

/// A tick or legend label: up to 4 significant digits, scientific for very small or
/// large values.
///
/// ```
/// use grainpack_io::pictures::labels::format_tick;
/// assert_eq!(format_tick(0.6000000000000001), "0.6");
/// assert_eq!(format_tick(2.5e-5), "2.5e-5");
/// ```
pub fn format_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(format_tick(0.0), "0");
        assert_eq!(format_tick(0.2), "0.2");
        assert_eq!(format_tick(0.6000000000000001), "0.6");
        assert_eq!(format_tick(100.0), "100");
        assert_eq!(format_tick(0.015), "0.015");
        assert_eq!(format_tick(2.5e-5), "2.5e-5");
    }
}
