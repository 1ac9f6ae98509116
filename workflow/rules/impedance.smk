# Impedance functions derived from the configured reference (issue #20): continuous fits per
# condition, their PCA family, the discrete sets of one condition, their tables and figures under
# results/impedance/. No job when impedance.reference is null.


if impedance_files():

    rule derive_impedance:
        input:
            _impedance.reference_file(config),
        output:
            impedance_files(),
        log:
            "results/logs/derive_impedance/impedance.log",
        benchmark:
            "results/benchmarks/derive_impedance/impedance.tsv"
        priority: PRIORITY_IMPEDANCE
        params:
            settings=_canonical(config["impedance"]),
            software=SOFTWARE,
            what="continuous fits (eq. 3.11-3.20) per condition, PCA family (ch. 4) and discrete sets (eq. 3.2-3.8)",
        script:
            "../scripts/derive_impedance.py"
