#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Reference OLS fit and Type II ANOVA from statsmodels, for phenoarm's effect-test tests.

Reads a CSV with a header (the response column and the regressor columns), fits
statsmodels.formula.api.ols("RESPONSE ~ T1 + T2 ...") -- with np.log(RESPONSE) when --log is
given -- and anova_lm(model, typ=2), and prints JSON:
  {"statsmodels_version", "nobs", "df_model", "df_resid",
   "params", "bse", "tvalues", "pvalues": {term: value}, "conf_int": {term: [lo, hi]},
   "rsquared", "rsquared_adj", "fvalue", "f_pvalue", "ssr", "mse_resid",
   "anova": {term: {"sum_sq", "df", "F", "PR(>F)"}}}
Numbers are written with full double precision (Python's repr). Exit code 3 when statsmodels
is missing (so callers can skip with a clear message). Run with Debian's interpreter
(/usr/bin/python3) where python3-statsmodels is installed.
"""
import argparse
import json
import sys

try:
    import numpy as np  # noqa: F401  (the formula's np.log is looked up here)
    import pandas as pd
    import statsmodels
    import statsmodels.formula.api as smf
    from statsmodels.stats.anova import anova_lm
except ImportError as exc:  # pragma: no cover - exercised by the skip path
    print(f"statsmodels not available: {exc}; install python3-statsmodels", file=sys.stderr)
    sys.exit(3)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("data", help="CSV with a header: the response and regressor columns")
    ap.add_argument("--response", required=True, help="response column")
    ap.add_argument("--terms", nargs="+", required=True, help="regressor columns, in order")
    ap.add_argument("--log", action="store_true", help="fit log(response)")
    ap.add_argument("--alpha", type=float, default=0.05, help="1 - confidence of conf_int")
    args = ap.parse_args()

    data = pd.read_csv(args.data)
    lhs = f"np.log({args.response})" if args.log else args.response
    model = smf.ols(f"{lhs} ~ " + " + ".join(args.terms), data).fit()
    anova = anova_lm(model, typ=2)
    ci = model.conf_int(alpha=args.alpha)

    def series(s):
        return {k: float(v) for k, v in s.items()}

    out = {
        "statsmodels_version": statsmodels.__version__,
        "nobs": float(model.nobs),
        "df_model": float(model.df_model),
        "df_resid": float(model.df_resid),
        "params": series(model.params),
        "bse": series(model.bse),
        "tvalues": series(model.tvalues),
        "pvalues": series(model.pvalues),
        "conf_int": {k: [float(ci.loc[k, 0]), float(ci.loc[k, 1])] for k in ci.index},
        "rsquared": float(model.rsquared),
        "rsquared_adj": float(model.rsquared_adj),
        "fvalue": float(model.fvalue),
        "f_pvalue": float(model.f_pvalue),
        "ssr": float(model.ssr),
        "mse_resid": float(model.mse_resid),
        "anova": {term: {col: float(anova.loc[term, col]) for col in ["sum_sq", "df", "F", "PR(>F)"]}
                  for term in args.terms},
    }
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
