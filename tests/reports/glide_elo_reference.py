"""A reference for GPTEval3D's Elo fit (utils/glide_elo.py, compute_glide_elo), written here from
its description: win counts A[i][j] (i beat j; a draw adds one to both sides), the loss
sum_{i != j} A[i][j] log(1 + 10^((e_j - e_i) / 400)), every rating from 1000, full-batch Adam
(lr 0.1, betas 0.9 and 0.999, eps 1e-8: torch's defaults) for 10,000 steps, and a frozen
method's gradient zeroed before each step, so that it stays where it started. Plain Python."""
import math

C = 400.0


def win_counts(methods, games):
    """A[i][j]: how often method i beat j; games are (m1, m2, result), result -1 m1 won, 1 m2 won, 0 a draw."""
    index = {m: k for k, m in enumerate(methods)}
    A = [[0.0] * len(methods) for _ in methods]
    for m1, m2, result in games:
        i, j = index[m1], index[m2]
        if result <= 0:
            A[i][j] += 1
        if result >= 0:
            A[j][i] += 1
    return A


def glide_elo(methods, games, frozen=(), steps=10_000, lr=0.1, init=1000.0):
    """{method: Elo} as GPTEval3D's Adam fit leaves them after `steps` steps."""
    A = win_counts(methods, games)
    n = len(methods)
    e = [init] * n
    m = [0.0] * n
    v = [0.0] * n
    b1, b2, eps = 0.9, 0.999, 1e-8
    k = math.log(10.0) / C
    pairs = [(i, j, A[i][j]) for i in range(n) for j in range(n) if i != j and A[i][j] > 0]
    for t in range(1, steps + 1):
        grad = [0.0] * n
        for i, j, a in pairs:  # d/dx log(1 + 10^(x / C)) = k / (1 + exp(-k x)), x = e_j - e_i
            w = a * k / (1.0 + math.exp(-k * (e[j] - e[i])))
            grad[j] += w
            grad[i] -= w
        for q in range(n):
            g = 0.0 if methods[q] in frozen else grad[q]
            m[q] = b1 * m[q] + (1 - b1) * g
            v[q] = b2 * v[q] + (1 - b2) * g * g
            e[q] -= lr * (m[q] / (1 - b1 ** t)) / (math.sqrt(v[q] / (1 - b2 ** t)) + eps)
    return {name: x for name, x in zip(methods, e)}
