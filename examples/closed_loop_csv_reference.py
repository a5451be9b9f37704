"""Close the MPC loop on a reference of your own, given as a CSV of t, x, y samples.

    python examples/closed_loop_csv_reference.py [OUT_DIR]

Writes the reference CSV and the loop's log (log.csv) to OUT_DIR (default: a temporary folder).
"""

import os
import sys
import tempfile

import numpy as np

from pdnn_circuit import MPCConfig, run_closed_loop
from pdnn_circuit.loop.trajectory import CsvTrajectory
from pdnn_circuit.testing import assert_realtime, assert_tracks

out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="pdnn_example_")
os.makedirs(out, exist_ok=True)

# a gentle S-curve at 0.4 m/s, sampled every 0.1 s
t = np.arange(0.0, 6.01, 0.1)
x, y = 0.4 * t, 0.3 * np.sin(0.5 * t)
path = os.path.join(out, "reference.csv")
with open(path, "w") as fh:
    fh.write("t,x,y\n")
    fh.writelines(f"{a:.3f},{b:.6f},{c:.6f}\n" for a, b, c in zip(t, x, y))

ref = CsvTrajectory.from_file(path)
start = ref.reference(0.0)
result = run_closed_loop(ref, duration=2.0, pose0=(start.x, start.y - 0.05, start.theta),
                         config=MPCConfig(N=3, Nu=2, q=1.0, r=0.1), solver="emulator", circuit="ideal")
result.to_csv(os.path.join(out, "log.csv"))
s = result.summary()
print(f"{s['steps']} samples: RMS position error {s['rms_position_error_m']:.4f} m, final "
      f"{s['final_position_error_m']:.4f} m, worst settling {s['max_settle_time_s'] * 1e6:.1f} µs "
      f"(real-time margin {s['realtime_margin']:.0f}); log in {out}")
assert_realtime(result, margin=100)
assert_tracks(result, final_max=0.05)
