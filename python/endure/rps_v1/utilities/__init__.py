"""Barrier certificates, controllers, mappings, graphs and helpers of endure.rps_v1."""
