"""Figures for one teleoperation run (simulator or distributed); entry point: plot_run_lib.cli.main."""
