//! Generates raw bindings to Debian's MuJoCo 2.2.2, builds the C shim that
//! turns `mju_error` into a recoverable error (see `src/mujoco/shim.c`),
//! generates raw bindings to Debian's PocketSphinx (`src/speech/sys.rs`),
//! and lists the files of `mjcf/` for the binary to carry (`plant::mjcf`).

use std::path::{Path, PathBuf};

const HEADER_DIR: &str = "/usr/include/mujoco";

fn main() {
    let include = std::env::var("MUJOCO_INCLUDE_DIR").unwrap_or_else(|_| HEADER_DIR.to_owned());
    let header = Path::new(&include).join("mujoco.h");
    println!("cargo:rerun-if-env-changed=MUJOCO_INCLUDE_DIR");
    println!("cargo:rerun-if-changed=src/mujoco/shim.c");
    println!("cargo:rerun-if-changed=src/mujoco/shim.h");
    if !header.exists() {
        eprintln!(
            "error: MuJoCo headers not found at {}: install the Debian package `libmujoco-dev` (apt-get install libmujoco-dev)",
            header.display()
        );
        std::process::exit(1);
    }
    let include_parent = Path::new(&include)
        .parent()
        .unwrap_or(Path::new("/usr/include"))
        .to_path_buf();

    cc::Build::new()
        .file("src/mujoco/shim.c")
        .include(&include_parent)
        .flag_if_supported("-std=c11")
        .warnings(true)
        .compile("beerpong_shim");
    println!("cargo:rustc-link-lib=dylib=mujoco");

    let bindings = bindgen::Builder::default()
        .header("src/mujoco/shim.h")
        .clang_arg(format!("-I{}", include_parent.display()))
        .allowlist_function("mj_.*")
        .allowlist_function("mju_.*")
        .allowlist_function("mjv_.*")
        .allowlist_function("mjr_.*")
        .allowlist_function("bp_.*")
        .allowlist_type("mj.*")
        .allowlist_var("mj.*")
        .derive_default(true)
        .layout_tests(false)
        .generate_comments(false)
        .parse_callbacks(Box::new(bindgen::CargoCallbacks::new()))
        .generate()
        .unwrap_or_else(|e| {
            eprintln!(
                "error: bindgen failed on {}: {e} (is `libclang-dev` installed?)",
                header.display()
            );
            std::process::exit(1);
        });
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindings
        .write_to_file(out.join("mujoco_sys.rs"))
        .expect("write bindings to OUT_DIR");
    bind_pocketsphinx(&out);
    embed_mjcf(&out);
}

/// Include folders of PocketSphinx and SphinxBase: pkg-config's, or
/// Debian's where pkg-config is missing.
fn sphinx_includes() -> Vec<String> {
    let from_pkg_config = std::process::Command::new("pkg-config")
        .args(["--cflags-only-I", "pocketsphinx"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned());
    match from_pkg_config {
        Some(flags) => flags.split_whitespace().map(str::to_owned).collect(),
        None => [
            "pocketsphinx",
            "sphinxbase",
            "x86_64-linux-gnu/sphinxbase",
            "aarch64-linux-gnu/sphinxbase",
        ]
        .map(|d| format!("-I/usr/include/{d}"))
        .to_vec(),
    }
}

/// Writes `pocketsphinx_sys.rs` and links the two libraries.
fn bind_pocketsphinx(out: &Path) {
    println!("cargo:rerun-if-changed=src/speech/sys.h");
    println!("cargo:rustc-link-lib=dylib=pocketsphinx");
    println!("cargo:rustc-link-lib=dylib=sphinxbase");
    let bindings = bindgen::Builder::default()
        .header("src/speech/sys.h")
        .clang_args(sphinx_includes())
        .allowlist_function("ps_(init|free|start_utt|process_raw|end_utt|get_hyp|get_logmath|set_jsgf_string|set_search|args|add_word|get_lattice)")
        .allowlist_function("ps_seg_(iter|next|word|frames|free)")
        .allowlist_function("ps_lattice_(bestpath|posterior)")
        .allowlist_function("ps_latnode_(iter|iter_next|iter_node|exits|baseword)")
        .allowlist_function("ps_latlink_(iter_next|iter_link|times|prob)")
        .allowlist_function("cmd_ln_(parse_r|free_r)")
        .allowlist_function("err_set_logfp")
        .allowlist_function("logmath_exp")
        .layout_tests(false)
        .generate_comments(false)
        .generate()
        .unwrap_or_else(|e| {
            eprintln!(
                "error: bindgen failed on the PocketSphinx headers: {e} (install the Debian package `libpocketsphinx-dev`)"
            );
            std::process::exit(1);
        });
    bindings
        .write_to_file(out.join("pocketsphinx_sys.rs"))
        .expect("write bindings to OUT_DIR");
}

/// Writes `mjcf_files.rs`: every file of `mjcf/` as `(name, bytes)`, read
/// in at compile time (`include_bytes!`), so that the binary needs no
/// source tree at run time.
fn embed_mjcf(out: &Path) {
    println!("cargo:rerun-if-changed=mjcf");
    let dir = Path::new(&std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it")).join("mjcf");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|entry| entry.expect("a readable mjcf/ entry").path())
        .filter(|path| path.is_file())
        .collect();
    files.sort();
    let mut code = String::from("&[\n");
    for path in &files {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .expect("UTF-8 file names in mjcf/");
        code.push_str(&format!(
            "    ({name:?}, include_bytes!({:?})),\n",
            path.display().to_string()
        ));
    }
    code.push_str("]\n");
    std::fs::write(out.join("mjcf_files.rs"), code).expect("write mjcf_files.rs to OUT_DIR");
}
