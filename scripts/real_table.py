"""The numbers behind scripts/real_bench: K-fold held-out runs on real scenes (a folder with images/,
model_txt/ and a mesh_*.ply, as the shared real scenes are laid out). Per scene and fold it runs
the default pipeline on the scene cut into 2x2 tiles and on the same scene as one tile, and, given
a texrecon binary, MVS-Texturing on the whole mesh with the training photos only. Every result is
scored by `utexgen eval` on the held-out photos of the fold, with the border lines of the 2x2
tiling for the seam jump, so the three columns are measured on the same photos and lines."""
import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import time

MIB = 1024 * 1024


def bad_input(message):
    """Exit status 2, as utexgen's for invalid input."""
    print(f"real_bench: {message}", file=sys.stderr)
    sys.exit(2)


def timed(command, log_path):
    """Runs command with stdout and stderr to log_path; (wall seconds, peak RSS in MiB) of the
    process and the children it waited for. Exits with the log's tail when it fails."""
    with open(log_path, "w") as log:
        started = time.monotonic()
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(process.pid, 0)
        wall = time.monotonic() - started
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        with open(log_path, errors="replace") as log:
            tail = log.read()[-3000:]
        sys.exit(f"{' '.join(command)} failed ({process.returncode}), log {log_path}:\n{tail}")
    return wall, usage.ru_maxrss * 1024 / MIB


def utexgen(binary, *args):
    result = subprocess.run([binary, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"utexgen {' '.join(args)} failed ({result.returncode}):\n{result.stderr[-3000:]}")


def scene_source(spec):
    """DIR or DIR:MESH. Without MESH: the folder's mesh_odm_*.ply (the dense one where a scene
    has two), else its only mesh_*.ply."""
    folder, mesh = spec, None
    if ":" in spec and spec.rsplit(":", 1)[1].lower().endswith((".ply", ".obj")):
        folder, mesh = spec.rsplit(":", 1)
    folder = os.path.abspath(folder)
    for needed in ("images", "model_txt"):
        if not os.path.isdir(os.path.join(folder, needed)):
            bad_input(f"scene {folder} has no {needed}/ folder")
    if mesh is None:
        meshes = sorted(glob.glob(os.path.join(folder, "mesh_odm_*.ply"))) or sorted(glob.glob(os.path.join(folder, "mesh_*.ply")))
        if len(meshes) != 1:
            bad_input(f"scene {folder}: name its mesh (--scene DIR:MESH.ply); found {len(meshes)}: "
                      + ", ".join(os.path.basename(m) for m in meshes))
        mesh = meshes[0]
    mesh = os.path.join(folder, mesh)
    if not os.path.isfile(mesh):
        bad_input(f"scene {folder}: no mesh {mesh}")
    return folder, mesh


def tiled_scene(binary, folder, mesh, grid, out):
    path = os.path.join(out, f"scene_{grid}")
    shutil.rmtree(path, ignore_errors=True)
    utexgen(binary, "tile", "--mesh", mesh, "--grid", grid, "--scene", os.path.join(folder, "model_txt"),
            "--images", os.path.join(folder, "images"), "--out", path)
    return path


def quaternion_matrix(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def colmap_views(model):
    """{image name: (camera line fields, qw qx qy qz tx ty tz)} of a COLMAP text model whose
    cameras are undistorted (PINHOLE or SIMPLE_PINHOLE): what a .cam file can hold exactly."""
    cameras = {}
    with open(os.path.join(model, "cameras.txt")) as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            kind, width, height, params = fields[1], int(fields[2]), int(fields[3]), [float(p) for p in fields[4:]]
            if kind == "PINHOLE":
                fx, fy, cx, cy = params
            elif kind == "SIMPLE_PINHOLE":
                fx, cx, cy = params
                fy = fx
            else:
                bad_input(f"{model}/cameras.txt:{number}: camera model {kind}; undistort it first (PINHOLE)")
            cameras[fields[0]] = (width, height, fx, fy, cx, cy)
    views = {}
    with open(os.path.join(model, "images.txt")) as f:
        lines = [line for line in f if not line.startswith("#")]
    # Two lines per image; the second (the 2D points) may be empty.
    for line in lines[0::2]:
        fields = line.split()
        if len(fields) < 10:
            continue
        views[fields[9]] = (cameras[fields[8]], [float(v) for v in fields[1:8]])
    return views


def write_cam_folder(views, names, images, path):
    """texrecon's input: <stem>.cam beside a link to every photo in names. The .cam holds the
    world-to-camera translation and row-major rotation, then f over the larger image side, no
    distortion, fy/fx and the principal point over width and height."""
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    for name in names:
        (width, height, fx, fy, cx, cy), (qw, qx, qy, qz, tx, ty, tz) = views[name]
        rotation = quaternion_matrix(qw, qx, qy, qz)
        focal = (fx if width >= height else fy) / max(width, height)
        stem = os.path.splitext(os.path.basename(name))[0]
        with open(os.path.join(path, stem + ".cam"), "w") as f:
            f.write(" ".join(repr(v) for v in [tx, ty, tz] + [rotation[r][c] for r in range(3) for c in range(3)]) + "\n")
            f.write(" ".join(repr(v) for v in (focal, 0.0, 0.0, fy / fx, cx / width, cy / height)) + "\n")
        os.symlink(os.path.join(images, name), os.path.join(path, os.path.basename(name)))


def png_size(path):
    with open(path, "rb") as f:
        header = f.read(24)
    if header[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"real_bench: {path} is not a PNG")
    return int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")


def half_texel_corrected(raw_dir, scored_dir):
    """A copy of texrecon's OBJ that eval reads with OBJ's texel convention. texrecon writes
    u = x / size and v = 1 - y / size for texel centre (x, y), where OBJ puts texel i's centre at
    (i + 0.5) / size, so every UV of a face moves by half a texel of that face's material texture:
    u + 0.5 / width, v - 0.5 / height. The textures are linked, not copied."""
    shutil.rmtree(scored_dir, ignore_errors=True)
    os.makedirs(scored_dir)
    objs = glob.glob(os.path.join(raw_dir, "*.obj"))
    if len(objs) != 1:
        sys.exit(f"real_bench: expected one OBJ from texrecon in {raw_dir}, found {len(objs)}")
    with open(objs[0]) as f:
        lines = f.read().split("\n")
    material_size = {}
    for mtl in glob.glob(os.path.join(raw_dir, "*.mtl")):
        shutil.copyfile(mtl, os.path.join(scored_dir, os.path.basename(mtl)))
        current = None
        with open(mtl) as f:
            for line in f:
                fields = line.split()
                if fields[:1] == ["newmtl"]:
                    current = fields[1]
                elif fields[:1] == ["map_Kd"] and current is not None:
                    texture = os.path.join(raw_dir, fields[1])
                    material_size[current] = png_size(texture)
                    link = os.path.join(scored_dir, fields[1])
                    if not os.path.lexists(link):
                        os.symlink(os.path.abspath(texture), link)
    # Each vt index takes the size of the material of the faces that use it; texrecon gives
    # every face its own texcoords, so a vt shared by two materials would be an error here.
    vt_size = {}
    material = None
    for line in lines:
        if line.startswith("usemtl "):
            material = line.split()[1]
        elif line.startswith("f "):
            if material not in material_size:
                sys.exit(f"real_bench: {objs[0]}: face with material {material!r} that has no map_Kd")
            for corner in line.split()[1:]:
                parts = corner.split("/")
                if len(parts) > 1 and parts[1]:
                    index = int(parts[1])
                    size = material_size[material]
                    if vt_size.setdefault(index, size) != size:
                        sys.exit(f"real_bench: {objs[0]}: texcoord {index} is used by textures of two sizes")
    out = []
    vt_index = 0
    for line in lines:
        if line.startswith("vt "):
            vt_index += 1
            u, v = (float(x) for x in line.split()[1:3])
            if vt_index in vt_size:
                width, height = vt_size[vt_index]
                u, v = u + 0.5 / width, v - 0.5 / height
            line = f"vt {u!r} {v!r}"
        out.append(line)
    with open(os.path.join(scored_dir, os.path.basename(objs[0])), "w") as f:
        f.write("\n".join(out))


def score(binary, scene_dir, result, holdout, fold, seam_scene):
    utexgen(binary, "eval", "--scene", scene_dir, "--result", result, "--holdout", str(holdout), "--holdout-fold",
            str(fold), "--seam-tiles", seam_scene)
    with open(os.path.join(result, "eval", "eval.json")) as f:
        e = json.load(f)
    pixels = sum(c["coverage"] for c in e["cameras"])  # in photos' worth of pixels: sizes are the scene's
    return {"psnr": e["psnr"], "gross": e["gross_error_rate"], "coverage": e["coverage"], "pixels": pixels,
            "jump_excess": e["seams"]["jump_excess"], "jump_pairs": e["seams"]["jump_pairs"], "photos": len(e["cameras"])}


def pooled(rows):
    """Folds together: PSNR and gross rate over all scored pixels, jump excess over all border
    pixel pairs, walls summed, the largest peak RSS."""
    pixels = sum(r["pixels"] for r in rows)
    mse = sum(r["pixels"] * 10 ** (-r["psnr"] / 10) for r in rows) / pixels
    pairs = sum(r["jump_pairs"] for r in rows)
    photos = sum(r["photos"] for r in rows)
    return {"psnr": 10 * math.log10(1 / mse), "gross": sum(r["pixels"] * r["gross"] for r in rows) / pixels,
            "coverage": sum(r["coverage"] * r["photos"] for r in rows) / photos,
            "jump_excess": sum(r["jump_excess"] * r["jump_pairs"] for r in rows) / pairs if pairs else 0.0,
            "wall": sum(r["wall"] for r in rows), "rss": max(r["rss"] for r in rows), "photos": photos}


def row(scene, fold, method, r):
    return (f"| {scene} | {fold} | {r['photos']} | {method} | {r['psnr']:.4f} | {100 * r['gross']:.4f} | "
            f"{100 * r['coverage']:.2f} | {r['jump_excess']:.5f} | {r['wall']:.2f} | {r['rss']:.0f} |")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--utexgen", required=True)
    parser.add_argument("--scene", action="append", required=True, help="DIR or DIR:MESH (repeatable)")
    parser.add_argument("--holdout", type=int, default=6)
    parser.add_argument("--folds", default="0", help="comma-separated folds, or 'all' for 0..K-1")
    parser.add_argument("--texrecon", help="MVS-Texturing's texrecon binary (no peer columns without it)")
    parser.add_argument("--peer-runs", type=int, default=2, help="texrecon runs per fold (it is not deterministic)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    folds = list(range(args.holdout)) if args.folds == "all" else [int(f) for f in args.folds.split(",")]
    if any(not 0 <= f < args.holdout for f in folds):
        bad_input(f"--folds must be within 0..{args.holdout - 1}")
    if args.texrecon and not os.access(args.texrecon, os.X_OK):
        bad_input(f"--texrecon {args.texrecon} is not an executable file")
    sources = [scene_source(spec) for spec in args.scene]
    # Read before anything runs, so a model texrecon cannot take stops the bench at once.
    scene_views = [colmap_views(os.path.join(folder, "model_txt")) if args.texrecon else {} for folder, _ in sources]
    methods = ["utexgen 2x2", "utexgen untiled"] + [f"MVS-Texturing untiled, run {i + 1}" for i in range(args.peer_runs if args.texrecon else 0)]

    lines = ["| scene | fold | held-out photos | method | PSNR dB | gross % | coverage % | seam jump excess | wall s | peak RSS MiB |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    for (folder, mesh), views in zip(sources, scene_views):
        name = os.path.basename(folder.rstrip("/"))
        out = os.path.join(args.out, name)
        os.makedirs(out, exist_ok=True)
        tiled = tiled_scene(args.utexgen, folder, mesh, "2x2", out)
        untiled = tiled_scene(args.utexgen, folder, mesh, "1x1", out)
        per_method = {m: [] for m in methods}
        for fold in folds:
            fold_dir = os.path.join(out, f"fold{fold}")
            os.makedirs(fold_dir, exist_ok=True)
            held = None
            for method, scene_dir in (("utexgen 2x2", tiled), ("utexgen untiled", untiled)):
                result = os.path.join(fold_dir, method.replace(" ", "_"))
                shutil.rmtree(result, ignore_errors=True)
                wall, rss = timed([args.utexgen, "run", "--scene", scene_dir, "--out", result, "--holdout", str(args.holdout),
                                   "--holdout-fold", str(fold), "--threads", str(args.threads), "--progress", "none",
                                   "--no-report"], result + ".log")
                with open(os.path.join(result, "run.json")) as f:
                    held = json.load(f)["held_out_views"]
                r = score(args.utexgen, scene_dir, result, args.holdout, fold, tiled) | {"wall": wall, "rss": rss}
                per_method[method].append(r)
                print(row(name, fold, method, r), flush=True)
                lines.append(row(name, fold, method, r))
            if args.texrecon:
                training = sorted(set(views) - set(held))
                cams = os.path.join(fold_dir, "texrecon_cams")
                write_cam_folder(views, training, os.path.join(folder, "images"), cams)
                for i in range(args.peer_runs):
                    method = methods[2 + i]
                    run_dir = os.path.join(fold_dir, f"texrecon_run{i + 1}")
                    shutil.rmtree(run_dir, ignore_errors=True)
                    os.makedirs(os.path.join(run_dir, "raw"))
                    wall, rss = timed([args.texrecon, f"--num_threads={args.threads}", "--no_intermediate_results", cams,
                                       mesh, os.path.join(run_dir, "raw", "textured")], os.path.join(run_dir, "texrecon.log"))
                    scored = os.path.join(run_dir, "scored")
                    half_texel_corrected(os.path.join(run_dir, "raw"), scored)
                    r = score(args.utexgen, tiled, scored, args.holdout, fold, tiled) | {"wall": wall, "rss": rss}
                    per_method[method].append(r)
                    print(row(name, fold, method, r), flush=True)
                    lines.append(row(name, fold, method, r))
        if len(folds) > 1:
            for method in methods:
                text = row(name, "all", method, pooled(per_method[method]))
                print(text, flush=True)
                lines.append(text)
    with open(os.path.join(args.out, "real_bench.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
