# SPDX-License-Identifier: Apache-2.0
"""Inputs several sections share: parameter set, run length, integrator x trace, ADC vectors."""

PARAMS = "table-3.2"
RUN_SECONDS = 60.0
VARIANTS = (("cvode", "csv"), ("cvode", "npy"), ("erk", "csv"), ("erk", "npy"))
ADC_VECTORS = "tests/vectors/adc_road.csv"
