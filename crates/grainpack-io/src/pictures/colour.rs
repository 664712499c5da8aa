//! The colours of every picture: a perceptual scale for radii (viridis-like) and the
//! polygon palette of the seed thesis's figures (by number of sides).

/// An opaque colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// Page background.
pub const WHITE: Rgb = Rgb(255, 255, 255);
/// Text, axes and disk outlines.
pub const INK: Rgb = Rgb(32, 32, 32);
/// Grid lines and the container outline.
pub const GREY: Rgb = Rgb(160, 160, 160);
/// Achieved (measured) data in charts.
pub const ACHIEVED: Rgb = Rgb(70, 110, 180);
/// Target (requested) data in charts.
pub const TARGET: Rgb = Rgb(215, 50, 40);

/// Stops of the radius scale, from the smallest radius (dark violet) to the largest
/// (yellow), evenly spaced.
const VIRIDIS: [[f64; 3]; 5] =
    [[68.0, 1.0, 84.0], [59.0, 82.0, 139.0], [33.0, 145.0, 140.0], [94.0, 201.0, 98.0], [253.0, 231.0, 37.0]];

/// The radius colour for `t` in `[0, 1]` (clamped; NaN counts as 0): linear between
/// the [`VIRIDIS`] stops.
pub fn viridis(t: f64) -> Rgb {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let c = |k: usize| (VIRIDIS[i][k] + f * (VIRIDIS[i + 1][k] - VIRIDIS[i][k])).round() as u8;
    Rgb(c(0), c(1), c(2))
}

/// Fill colours of contact polygons with 3, 4, 5, 6 and 7 or more sides (light green,
/// light blue, sand, salmon, red: triangles are the dense, stable cells).
pub const POLYGON_FILLS: [Rgb; 5] =
    [Rgb(0xbf, 0xe3, 0xb4), Rgb(0xa9, 0xc8, 0xf0), Rgb(0xf6, 0xd9, 0x8b), Rgb(0xf4, 0xa5, 0x82), Rgb(0xd6, 0x60, 0x4d)];

/// The fill of a polygon with `sides` sides (3 or fewer: the triangle colour).
pub fn polygon_fill(sides: usize) -> Rgb {
    POLYGON_FILLS[sides.clamp(3, 7) - 3]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_ends_and_hex() {
        assert_eq!(viridis(0.0).hex(), "#440154");
        assert_eq!(viridis(1.0).hex(), "#fde725");
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
        assert_eq!(polygon_fill(3), POLYGON_FILLS[0]);
        assert_eq!(polygon_fill(12), POLYGON_FILLS[4]);
    }

    #[test]
    fn scale_gets_brighter() {
        let lum = |c: Rgb| 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
        let mut last = -1.0;
        for k in 0..=20 {
            let l = lum(viridis(k as f64 / 20.0));
            assert!(l > last, "luminance must increase along the scale");
            last = l;
        }
    }
}
