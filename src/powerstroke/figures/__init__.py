"""Figures drawn from model outputs (matplotlib, imported only when a picture is asked for)."""
