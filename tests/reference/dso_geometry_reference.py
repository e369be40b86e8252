"""DSO's geometry measure (RuiningLi/dso, evaluation/evaluate_geometry.py) written from its published
function with the libraries it uses: trimesh's surface sampling and scipy's cKDTree. Its ICP is
open3d's point-to-point registration_icp, written here with numpy (open3d's wheel is 400 MB with its
dependencies and needs libGL; see docs/protocol.md §3.4): from identity, each source point's nearest
target point within the threshold is its correspondence, each update is the least-squares rigid
motion of the correspondences (Kabsch), and the loop stops after 50 updates or when fitness and
inlier RMSE each change by less than 1e-6, as open3d's loop does.

    dso_geometry(generated_path, reference_path, seed) -> (fscore, chamfer)
"""
import numpy as np
import trimesh
from scipy.spatial import cKDTree


def _normalised(path):
    """The mesh of `path` scaled and centred by its bounding box to [-0.5, 0.5]^3 (largest side)."""
    mesh = trimesh.util.concatenate(trimesh.load(path, process=False, force="mesh"))
    lo, hi = mesh.bounds
    mesh.apply_translation(-(lo + hi) / 2)
    mesh.apply_scale(1.0 / np.max(hi - lo))
    return mesh


def _correspond(tree, points, threshold):
    d, j = tree.query(points, k=1, distance_upper_bound=threshold)
    ok = d < threshold
    fitness = float(ok.mean())
    rmse = float(np.sqrt(np.mean(d[ok] ** 2))) if ok.any() else 0.0
    return ok, j, fitness, rmse


def _kabsch(source, target):
    """The rotation R and translation t minimising |R source + t - target|^2 (no reflection)."""
    cs, ct = source.mean(axis=0), target.mean(axis=0)
    u, _, vt = np.linalg.svd((source - cs).T @ (target - ct))
    flip = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    r = vt.T @ flip @ u.T
    return r, ct - r @ cs


def icp_point_to_point(source, target, threshold=0.02, max_iterations=50, tolerance=1e-6):
    """`source` moved onto `target` as open3d's registration_icp with point-to-point estimation does."""
    tree = cKDTree(target)
    ok, j, fitness, rmse = _correspond(tree, source, threshold)
    for _ in range(max_iterations):
        if ok.any():
            r, t = _kabsch(source[ok], target[j[ok]])
            source = source @ r.T + t
        ok2, j2, fitness2, rmse2 = _correspond(tree, source, threshold)
        settled = abs(fitness2 - fitness) < tolerance and abs(rmse2 - rmse) < tolerance
        ok, j, fitness, rmse = ok2, j2, fitness2, rmse2
        if settled:
            break
    return source


def dso_geometry(generated_path, reference_path, seed, n_points=10000, tau=0.05):
    """DSO's compute_metrics after its normalisation: (F-score at tau, Chamfer)."""
    gen = _normalised(generated_path)
    ref = _normalised(reference_path)
    gen_points, _ = trimesh.sample.sample_surface(gen, n_points, seed=seed)
    ref_points, _ = trimesh.sample.sample_surface(ref, n_points, seed=seed + 1)
    gen_points = icp_point_to_point(np.asarray(gen_points), np.asarray(ref_points))
    to_ref, _ = cKDTree(ref_points).query(gen_points)
    to_gen, _ = cKDTree(gen_points).query(ref_points)
    precision, recall = np.mean(to_ref < tau), np.mean(to_gen < tau)
    fscore = 0.0 if precision + recall == 0 else 2 * precision * recall / (precision + recall)
    return float(fscore), float((np.mean(to_ref) + np.mean(to_gen)) / 2)
