"""The ``-floor`` rows' policy (``FLOOR_POLICY`` of ``benchmarks/reproduce.sh``), for the analysis scripts beside it."""

#: ``--hyperparams`` item: the thesis's networks and init with the original HPG code's probability floor.
FLOOR_POLICY = (
    "policy_kwargs=dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12)"
)
