"""Reports: the paper's tables, t-tests and Figure 5 from a results directory."""
