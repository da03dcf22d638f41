//! The world the aircraft flies in: the air mass ([`wind`], the standard
//! [`atmosphere`]), the ground target's true motion ([`target`]), and the
//! geodesy between the local frame and the globe ([`geo`]).

pub mod atmosphere;
pub mod geo;
pub mod target;
pub mod wind;
