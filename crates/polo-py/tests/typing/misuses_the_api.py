"""Calls the types must reject: `mypy --strict` has to report one error per marked line
(tests/test_typing.py), which shows the package's annotations reach a user's type checker."""

import fishpolo

fishpolo.BlockerEnv(max_steps="3000")  # error: arg-type
fishpolo.VectorBlockerEnv(num_envs=2.5)  # error: arg-type
fishpolo.evaluate("handcoded", trials=None)  # error: arg-type
fishpolo.load_policy(42)  # error: arg-type
rules: str = fishpolo.load_policy("policy.bin").rules  # error: assignment
