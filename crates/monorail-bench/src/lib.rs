//! Criterion benches of the monorail core: `cargo bench -p monorail-bench` (all), or one of
//! `--bench train_step` (one step of each integrator and its kernels), `--bench route_step`
//! (one step of a loaded route), `--bench mode_shapes` (the mode-shape kernels). The library
//! itself is empty; the benches are in `benches/`.
