//! An onboard camera on a two-axis gimbal: its frames and pinhole
//! ([`geometry`]), the gimbal's servo ([`gimbal`]), and the target located
//! from its pixels ([`geolocation`]). The camera stage of the loop
//! (`runner::stages::camera`) puts them together; the summary's figures of
//! what it saw are in [`stats`].

pub mod geolocation;
pub mod geometry;
pub mod gimbal;
pub mod stats;
