//! The one template environment of every page (the comparison report, the sweep page):
//! strict, so that a value the template names and the page does not give is an error, never
//! an empty string.

use minijinja::{Environment, UndefinedBehavior, Value};

/// The template `source` (called `name` in errors) rendered with `ctx`.
pub fn render(name: &'static str, source: &'static str, ctx: Value) -> Result<String, minijinja::Error> {
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    env.add_template(name, source)?;
    env.get_template(name)?.render(ctx)
}
