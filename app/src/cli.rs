//! The command-line contract of DESIGN.md §4, as clap types.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

#[derive(Debug, Parser)]
#[command(
    name = "ubershade",
    version,
    about = "A material editor on a deferred renderer"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Built-in scene to open the editor on.
    #[arg(long)]
    pub scene: Option<String>,
    /// An OBJ model or a RON scene to open.
    pub file: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene to a PNG.
    Render(RenderArgs),
    /// Evaluate a BRDF for JSON lines of directions read from stdin.
    Brdf(BrdfArgs),
    /// Compute per-vertex tangents of an OBJ and write them as CSV.
    Tangents(TangentArgs),
    /// Benchmark speed against accuracy.
    Bench(BenchArgs),
    /// Print the adapter, backend, limits, features and g-buffer layout.
    Info,
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A built-in scene name or a .ron scene file.
    #[arg(long)]
    pub scene: Option<String>,
    /// An OBJ model to place in the scene (replacing its objects).
    #[arg(long)]
    pub obj: Option<PathBuf>,
    /// What to show.
    #[arg(long, default_value = "final")]
    pub view: String,
    /// Overlay the wireframe.
    #[arg(long)]
    pub wireframe: bool,
    /// Output size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Replace the lights with a seeded random cloud of N lights.
    #[arg(long)]
    pub lights: Option<u32>,
    /// Unit-vector encoding of the g-buffer.
    #[arg(long)]
    pub encoding: Option<String>,
    /// G-buffer precision.
    #[arg(long)]
    pub precision: Option<String>,
    /// Light culling strategy: naive, tiled, tiled-2.5d (tiles with depth
    /// masks) or auto (the default: naive below 16 lights, tiled from there).
    #[arg(long)]
    pub culling: Option<String>,
    /// Environment light: uniform[:R,G,B] (uniform alone: the white
    /// furnace), sky (the built-in procedural HDR sky) or an
    /// equirectangular .hdr / .exr file.
    #[arg(long)]
    pub environment: Option<String>,
    /// Scale on the environment's radiance (0 to 10000; default 1).
    #[arg(long, allow_negative_numbers = true)]
    pub env_intensity: Option<f32>,
    /// Yaw of the environment about +y, in degrees.
    #[arg(long, allow_negative_numbers = true)]
    pub env_rotation: Option<f32>,
    /// How environment light is computed: reference (progressive Monte
    /// Carlo, MIS between environment and BRDF sampling), prefiltered
    /// (split sum) or filtered (filtered importance sampling of each
    /// model's lobe, the sun separated).
    #[arg(long)]
    pub ibl: Option<String>,
    /// Specular samples per pixel of the filtered path (1 to 1024;
    /// default 32; a lobe narrow both ways takes half).
    #[arg(long)]
    pub ibl_samples: Option<u32>,
    /// Samples per pixel of the reference path (1 to 65536; default 256).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Tone mapping of the final view, after exposure: clamp, reinhard or
    /// aces (PNG output only; EXR holds the linear radiance).
    #[arg(long)]
    pub tonemap: Option<String>,
    /// Exposure of the final view in stops (EV): radiance × 2^EV before
    /// tone mapping, within ±20 EV.
    #[arg(long, allow_negative_numbers = true)]
    pub exposure: Option<f32>,
    /// Print one line of frame statistics to stdout: objects, triangles
    /// drawn per frame and the geometry pass's draw calls.
    #[arg(long)]
    pub stats: bool,
    /// Output file: .png (what the screen shows) or .exr (linear radiance,
    /// 32-bit float RGBA, before exposure and tone mapping).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum BrdfBackend {
    Cpu,
    Gpu,
}

#[derive(Debug, Args)]
#[command(after_help = ubershade_renderer::material_models::cli_help())]
pub struct BrdfArgs {
    /// A material model's CLI name (listed below).
    #[arg(long)]
    pub material: String,
    /// NAME=VALUE, repeatable (parameters listed below).
    #[arg(long = "param")]
    pub params: Vec<String>,
    #[arg(long, value_enum, default_value = "cpu")]
    pub backend: BrdfBackend,
}

#[derive(Debug, Args)]
pub struct TangentArgs {
    pub file: PathBuf,
    /// seed or mikktspace.
    #[arg(long, default_value = "seed")]
    pub method: String,
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The short sweep: lights 1,256,1024 × naive,tiled × f32,compact, octahedral, 5 frames.
    #[arg(long)]
    pub quick: bool,
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Output folder: bench.json, speed-vs-accuracy.png, lights-scaling.png.
    #[arg(long)]
    pub out: PathBuf,
    /// Narrow the sweep: comma-separated light counts.
    #[arg(long)]
    pub lights: Option<String>,
    /// Narrow the sweep: comma-separated culling strategies (naive, tiled, tiled-2.5d, auto;
    /// forward times the forward reference too).
    #[arg(long)]
    pub culling: Option<String>,
    /// Narrow the sweep: comma-separated precisions (f32, f16, compact).
    #[arg(long)]
    pub precision: Option<String>,
    /// Narrow the sweep: comma-separated encodings.
    #[arg(long)]
    pub encoding: Option<String>,
    /// Narrow the sweep: comma-separated scenes (many-lights, stacked-panels).
    #[arg(long)]
    pub scenes: Option<String>,
    /// Timed frames per configuration (at least 1; the sweeps' default is 20, 5 with --quick).
    #[arg(long)]
    pub frames: Option<usize>,
    /// Add to the bench.json already in --out (same adapter and size): the
    /// charts and summary then cover every run.
    #[arg(long)]
    pub append: bool,
    /// Also measure the floor: per precision, a fullscreen pass that only
    /// writes the g-buffer's bytes and one that only reads them (bench.json
    /// "floor"; the summary states each pass as a ratio to it).
    #[arg(long)]
    pub floor: bool,
    /// Measure nothing: redraw the charts and summary from DIR/bench.json.
    #[arg(long)]
    pub replot: bool,
    /// What lights the frames: `point` (the point-light sweep, the default)
    /// or `ibl` (the environment paths on material-test under the sky:
    /// reference at 1/4/16/64/256 spp, prefiltered and filtered at 8/16/32/64 samples, against a converged
    /// 4096-spp reference, and the one-point-light baseline) or `convergence` (the editor's
    /// reference path on material-test under the sky at --size, before and after its scheduler:
    /// seconds until the shown image is within mean FLIP 0.01 of a 1024-spp reference;
    /// convergence.json and convergence.md).
    #[arg(long, default_value = "point")]
    pub lighting: String,
}
