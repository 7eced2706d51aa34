"""One colour per planner variant, for every figure of every report (mission, floor, load_worth,
movebase), so a variant looks the same everywhere and no two share one."""

COLOURS = {
    "E0": "tab:red", "E": "tab:blue", "E-nominal": "tab:orange", "E-oracle": "tab:green",
    "E-mlp": "tab:purple", "E-mlp-nominal": "tab:pink", "E-mlp-oracle": "tab:olive",
    "E-norm": "tab:cyan", "E-oracle-norm": "magenta",
    "dwa": "tab:gray", "dwa-default": "goldenrod", "dwa-sim-time-3": "sienna",
    "floor": "black",
}
