"""SORT-style multi-person tracker, 360-degree registration, feature bank and re-identification."""
