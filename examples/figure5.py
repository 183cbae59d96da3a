"""The paper's Figure 5 from one vectorised call per theorem.

Theorem 2's (Figure 5a) and Theorem 3's (Figure 5b) discrepancy C over the branch
length k in [1, 50] and the model error eps in [0, 1] (eps_m for Theorem 2, eps_m' for
Theorem 3), with eps_pi = 1 - eps and r_max = 1 as in the figure's caption, at
gamma = 0.9, 0.99, 0.999; in white, the k that minimises C in each column. The grid is
the one `m3po plot contour --theorem T --panel` draws (docs/plots.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/figure5.py --out figure5.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # Files only: no display needed.
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402
from matplotlib.ticker import LogLocator, MaxNLocator  # noqa: E402

import m3po  # noqa: E402

GAMMAS = (0.9, 0.99, 0.999)
# Figure 5a is Theorem 2 over eps_m, Figure 5b Theorem 3 over eps_m'.
PANELS = ((2, "eps_m", "$\\epsilon_m$"), (3, "eps_m_prime", "$\\epsilon_{m'}$"))


def grid(theorem, error, form, k_max, eps_steps):
    """C[gamma, k, eps] for every panel of one theorem, in one call."""
    gamma = np.array(GAMMAS)[:, None, None]
    k = np.arange(1, k_max + 1)[:, None]
    eps = np.arange(eps_steps) / (eps_steps - 1)  # i / (n - 1), as m3po plot contour
    c = m3po.bounds.discrepancy(theorem, form, gamma, k, eps_pi=1.0 - eps, **{error: eps})
    return k[:, 0], eps, c


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="figure5.png", help="image file (PNG or SVG by its name)")
    parser.add_argument("--form", default="published", choices=m3po.bounds.FORMS)
    parser.add_argument("--k-max", type=int, default=50)
    parser.add_argument("--eps-steps", type=int, default=101)
    args = parser.parse_args()

    fig, axes = plt.subplots(len(PANELS), len(GAMMAS), figsize=(5 * len(GAMMAS), 4.2 * len(PANELS)),
                             constrained_layout=True)
    for row, (theorem, error, label) in enumerate(PANELS):
        k, eps, c = grid(theorem, error, args.form, args.k_max, args.eps_steps)
        # np.argmin keeps the first, i.e. smallest, k on ties, as bounds::ChooseK does.
        best_k = k[np.argmin(c, axis=1)]
        for col, gamma in enumerate(GAMMAS):
            ax, values = axes[row, col], c[col]
            # C grows like 1/(1 - gamma)^2: a log colour scale where it spans decades (docs/plots.md).
            low, high = values.min(), values.max()
            log = low > 0 and high / low >= 100
            norm = LogNorm(low, high) if log else Normalize(low, high)
            mesh = ax.pcolormesh(eps, k, values, norm=norm, shading="nearest", cmap="viridis")
            levels = LogLocator(subs=(1, 2, 5)) if log else MaxNLocator(8)
            ax.contour(eps, k, values, colors="black", linewidths=0.5, norm=norm, locator=levels)
            ax.plot(eps, best_k[col], color="white", linewidth=1.5, label="argmin k")
            ax.set_title(f"Theorem {theorem}, $\\gamma$ = {gamma}")
            ax.set_xlabel(label)
            ax.set_ylabel("k")
            fig.colorbar(mesh, ax=ax, label="C")
        axes[row, 0].legend(loc="upper right")
    fig.suptitle(f"Figure 5: discrepancy C ({args.form} form, $\\epsilon_\\pi$ = 1 - $\\epsilon$, $r_{{max}}$ = 1)")
    fig.savefig(args.out, dpi=80)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
