"""hf_evaluation: the paper's evaluation in simulation (docs/evaluation.md)."""
