"""The thesis's figures in order: number -> builder (parameter set -> FigureData)."""

from __future__ import annotations

from . import thesis_ch4 as ch4
from . import thesis_ch5 as ch5

FIGURES = {
    "4.2": ch4.fig_4_2, "4.3": ch4.fig_4_3, "4.4": ch4.fig_4_4, "4.5": ch4.fig_4_5, "4.6": ch4.fig_4_6,
    "4.7": ch4.fig_4_7, "4.8": ch4.fig_4_8,
    "5.1": ch5.fig_5_1, "5.2": ch5.fig_5_2, "5.3": ch5.fig_5_3, "5.4": ch5.fig_5_4, "5.5": ch5.fig_5_5,
    "5.6": ch5.fig_5_6, "5.7": ch5.fig_5_7, "5.8": ch5.fig_5_8, "5.9": ch5.fig_5_9, "5.10": ch5.fig_5_10,
    "5.11": ch5.fig_5_11, "5.12": ch5.fig_5_12,
}
