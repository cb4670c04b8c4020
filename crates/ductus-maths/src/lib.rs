//! Portable maths: the transcendental functions of ductus, with the same bits on every machine.
//!
//! `f64::exp`, `ln`, `powf`, `sin_cos`, `atan2`, `hypot` and the other transcendental methods of
//! the standard library call the platform's C maths library, whose results differ in their last
//! bits between platforms (glibc, macOS, Windows, musl) and between its versions. A job split over
//! batch machines of different kinds must still give identical bytes, so every transcendental
//! function whose result can reach an output goes through this crate instead: each is the pure
//! Rust implementation of the [`libm`] crate, the same code and so the same bits everywhere.
//!
//! What is portable without it is left to the standard library: `+ - * /`, `sqrt`, `mul_add`,
//! `abs`, `floor`, `ceil`, `round`, `to_radians` and `to_degrees` (a multiplication) are exact
//! or correctly rounded by IEEE 754. [`powi`] is here too, as multiplications in a fixed order:
//! the standard one's rounding is left unspecified.
//!
//! The workspace's `clippy.toml` disallows the standard methods, so a new `x.exp()` fails
//! `cargo clippy`. `libm` uses hardware instructions only for correctly rounded operations
//! (`sqrt`, `fma`), except on x86 without SSE2, which ductus does not claim to cover.

/// e to the power `x`.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// The natural logarithm of `x`.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// The base-10 logarithm of `x`.
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

/// `x` to the power `y`.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// `x` to the integer power `n`: squarings and products in a fixed order, the same on every
/// platform and in every build (the standard `powi` leaves its rounding unspecified). Exact for
/// small integers and powers of ten up to 10²².
#[inline]
pub fn powi(x: f64, n: i32) -> f64 {
    let mut base = x;
    let mut e = n.unsigned_abs();
    let mut result = 1.0;
    while e > 0 {
        if e & 1 == 1 {
            result *= base;
        }
        e >>= 1;
        if e > 0 {
            base *= base;
        }
    }
    if n < 0 { 1.0 / result } else { result }
}

/// The sine of `x` (radians).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// The cosine of `x` (radians).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// The sine and the cosine of `x` (radians), in that order, as `f64::sin_cos`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// The tangent of `x` (radians).
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// The arc sine of `x`, in [-π/2, π/2]; NaN outside [-1, 1].
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// The arc cosine of `x`, in [0, π]; NaN outside [-1, 1].
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// The angle of the point (`x`, `y`) from the x axis, in (-π, π], as `y.atan2(x)`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// The length of the vector (`x`, `y`) without undue overflow or underflow, as `x.hypot(y)`.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powi_multiplies() {
        assert_eq!(powi(3.0, 0), 1.0);
        assert_eq!(powi(3.0, 1), 3.0);
        assert_eq!(powi(3.0, 2), 9.0);
        assert_eq!(powi(1.5, 3), 1.5 * (1.5 * 1.5));
        assert_eq!(powi(2.0, -60), 1.0 / (1u64 << 60) as f64);
        for k in 0..=22 {
            assert_eq!(powi(10.0, k), format!("1e{k}").parse::<f64>().unwrap());
        }
        assert_eq!(powi(10.0, -3), 1.0 / 1000.0);
    }

    #[test]
    fn functions_agree_with_their_definitions() {
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0);
        assert!(close(exp(1.0), std::f64::consts::E));
        assert!(close(ln(std::f64::consts::E), 1.0));
        assert!(close(log10(1000.0), 3.0));
        assert!(close(powf(2.0, 0.5), std::f64::consts::SQRT_2));
        assert!(close(sin(std::f64::consts::FRAC_PI_6), 0.5));
        assert!(close(cos(std::f64::consts::FRAC_PI_3), 0.5));
        assert!(close(tan(std::f64::consts::FRAC_PI_4), 1.0));
        assert!(close(acos(0.0), std::f64::consts::FRAC_PI_2));
        assert!(close(atan2(1.0, -1.0), 3.0 * std::f64::consts::FRAC_PI_4));
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert_eq!(sin_cos(0.7), (sin(0.7), cos(0.7)));
    }
}
