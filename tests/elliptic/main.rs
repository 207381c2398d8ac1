//! The hand-written elliptic functions against mpmath tables, and the
//! identities the paper relies on.

mod identities;
mod jacobi_table;
mod weierstrass_table;

#[path = "../support/table.rs"]
mod table;

/// Named tolerances of these tests.
mod tolerances {
    /// `sn, cn, dn`: error in units of ε relative to the value (the
    /// "few ulps" of the issue), for |u| up to 2²⁰ K (2.6·10⁵ periods 4K;
    /// measured: ≤ 6.0 ε).
    pub const ULPS_SN_CN_DN: f64 = 8.0;
    /// `am`: absolute error in units of ε·max(1, |am|).
    pub const ULPS_AM: f64 = 8.0;
    /// `K(m)`, relative in units of ε, against the double nearest the
    /// table's `K` (measured: within 1 ulp of it).
    pub const ULPS_K: f64 = 2.0;
    /// `K(m)` by the AGM of the Gauss transformation
    /// (`complete_k_and_lambda_pi`, the envelope's path), relative in units of ε.
    pub const ULPS_K_AGM: f64 = 4.0;
    /// `F(φ | m)`, relative in units of ε, with `φ` from the table's rounded
    /// `sn`, `cn` (measured: ≤ 1.5 ε).
    pub const ULPS_F: f64 = 4.0;
    /// Weierstrass and Jacobi-zeta values against mpmath: relative to
    /// max(1, |value|).
    pub const REL_LATTICE: f64 = 1e-13;
    /// Identities evaluated in double precision.
    pub const ABS_IDENTITY: f64 = 1e-13;
    /// Legendre's relation of `K`, `E`, `K′`, `E′`: residual in units of ε
    /// relative to its largest term (measured: ≤ 2.4 ε).
    pub const ULPS_LEGENDRE: f64 = 8.0;
}
