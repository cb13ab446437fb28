"""Where each coordinate sits in the human model's q (one statement for its force elements).

The human model's coordinates (:mod:`kneelig.dynamics.human_model`)::

    q = [x, y, φ, θa, d, a, θk, θh]      [m, m, rad, rad, m, m, rad, rad]

the ankle's position, the foot's pitch, ankle dorsiflexion, the knee's distraction d and the
tibia's anterior translation a under the femur (:mod:`kneelig.dynamics.knee`'s), knee flexion
and hip flexion; q̇ follows in the same order, so that a kernel's state ``s = [q, q̇]`` holds
q̇_i at ``s[SIZE + i]``.
"""

from __future__ import annotations

SIZE = 8
"""The human model's number of coordinates."""

X, Y, PITCH, ANKLE, DISTRACTION, ANTERIOR, KNEE, HIP = range(SIZE)
"""The index of each coordinate in q."""

JOINTS = (ANKLE, KNEE, HIP)
"""The joint muscles' joints: ankle dorsiflexion, knee flexion, hip flexion."""
