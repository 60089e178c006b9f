//! ubershade's integration tests, in one test binary (one link of wgpu).

mod adaptive;
mod cli;
mod cli_messages;
mod compact;
mod corpus;
mod culling;
mod editing;
mod encodings;
mod environment;
mod environment_bright;
mod environment_fast_paths;
mod environment_refine;
mod floor;
mod forward;
mod furnace;
mod goldens;
mod gpu_vs_cpu;
mod pass_timings;
mod scene_fields;
mod stability;
mod texture_semantics;
mod tonemap;
mod window;
