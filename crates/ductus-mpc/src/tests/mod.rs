//! Tests of the method against independent references: closed forms, the other solver, the
//! paper's figures turned into measurable claims.

mod agreement;
mod bezier;
mod common;
mod errors;
mod kinematics;
mod minimum_jerk;
mod no_panic;
mod responses;
mod sampling;
