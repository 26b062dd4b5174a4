//! The studies of `xcheck bench`: [`convergence`] (the soft models towards the rigid one),
//! [`work_precision`] (integrators: error against work) and [`scale`] (cost against link
//! count). Each runs models from the judge's registry and writes markdown, CSV, JSON and a
//! figure through one writer.

pub mod convergence;
pub mod scale;
mod study;
pub mod work_precision;
mod write_scale;

/// The JSON Schema of each study's document, by file stem: `bench-study`, `convergence`,
/// `scale`.
pub fn schemas() -> Vec<(&'static str, schemars::Schema)> {
    use report::json::schema_of;
    vec![
        schema_of::<&'static work_precision::Study>("bench-study"),
        schema_of::<&'static convergence::Study>("convergence"),
        schema_of::<&'static scale::Study>("scale"),
    ]
}
