//! A plane vector (north, east), for the laws that PX4 and ArduPilot write
//! in vectors (NPFG, L1): `Copy`, on the stack, so an evaluation never
//! allocates.

/// A vector in the horizontal plane: north and east components.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct V2 {
    /// North component.
    pub n: f64,
    /// East component.
    pub e: f64,
}

impl V2 {
    /// The vector (n, e).
    #[inline]
    pub const fn new(n: f64, e: f64) -> Self {
        Self { n, e }
    }

    /// The unit vector at angle `a` from North toward East.
    #[inline]
    pub fn from_angle(a: f64) -> Self {
        Self::new(libm::cos(a), libm::sin(a))
    }

    /// Scalar product.
    #[inline]
    pub fn dot(self, o: V2) -> f64 {
        self.n * o.n + self.e * o.e
    }

    /// The plane cross product n₁e₂ − e₁n₂: positive when `o` lies
    /// clockwise of `self` seen from above (to its right, in NED).
    #[inline]
    pub fn cross(self, o: V2) -> f64 {
        self.n * o.e - self.e * o.n
    }

    /// Length.
    #[inline]
    pub fn norm(self) -> f64 {
        libm::hypot(self.n, self.e)
    }

    /// `self` times `k`.
    #[inline]
    pub fn scale(self, k: f64) -> V2 {
        V2::new(self.n * k, self.e * k)
    }

    /// `self` turned 90° clockwise seen from above (to the right, in NED).
    #[inline]
    pub fn right(self) -> V2 {
        V2::new(-self.e, self.n)
    }

    /// Direction from North toward East, rad.
    #[inline]
    pub fn angle(self) -> f64 {
        libm::atan2(self.e, self.n)
    }
}

impl core::ops::Add for V2 {
    type Output = V2;
    #[inline]
    fn add(self, o: V2) -> V2 {
        V2::new(self.n + o.n, self.e + o.e)
    }
}

impl core::ops::Sub for V2 {
    type Output = V2;
    #[inline]
    fn sub(self, o: V2) -> V2 {
        V2::new(self.n - o.n, self.e - o.e)
    }
}
