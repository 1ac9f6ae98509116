# One rule per thesis figure: PDF, 200-dpi PNG (in the report) and the CSV of the data behind it.
# README.md maps thesis figure numbers to these files and to the modules in src/gaitstats/figures/.


rule render_fig3_1_ankle_impedance_by_set:
    output:
        pdf="results/figures/fig3_1_ankle_impedance_by_set.pdf",
        png=report(
            "results/figures/fig3_1_ankle_impedance_by_set.png",
            caption="../report/fig3_1_ankle_impedance_by_set.rst",
            category="Figures",
            subcategory="Chapter 3",
        ),
        data="results/figures/fig3_1_ankle_impedance_by_set.csv",
    log:
        "results/logs/render_figure/fig3_1_ankle_impedance_by_set.log",
    params:
        module="ankle_impedance_by_set",
    script:
        "../scripts/render_figure.py"


rule render_fig3_3_ankle_curves_by_set:
    input:
        curves="results/curves/reference_angle_sets.csv",
        metrics="results/metrics/reference_angle_sets.csv",
    output:
        pdf="results/figures/fig3_3_ankle_curves_by_set.pdf",
        png=report(
            "results/figures/fig3_3_ankle_curves_by_set.png",
            caption="../report/fig3_3_ankle_curves_by_set.rst",
            category="Figures",
            subcategory="Chapter 3",
        ),
        data="results/figures/fig3_3_ankle_curves_by_set.csv",
    log:
        "results/logs/render_figure/fig3_3_ankle_curves_by_set.log",
    params:
        module="ankle_curves_by_set",
    script:
        "../scripts/render_figure.py"


rule render_fig3_5_continuous_parameter_functions:
    output:
        pdf="results/figures/fig3_5_continuous_parameter_functions.pdf",
        png=report(
            "results/figures/fig3_5_continuous_parameter_functions.png",
            caption="../report/fig3_5_continuous_parameter_functions.rst",
            category="Figures",
            subcategory="Chapter 3",
        ),
        data="results/figures/fig3_5_continuous_parameter_functions.csv",
    log:
        "results/logs/render_figure/fig3_5_continuous_parameter_functions.log",
    params:
        module="continuous_parameter_functions",
    script:
        "../scripts/render_figure.py"


rule render_fig3_7_discrete_vs_continuous_curves:
    input:
        curves="results/curves/continuous_vs_discrete.csv",
        metrics="results/metrics/continuous_vs_discrete.csv",
    output:
        pdf="results/figures/fig3_7_discrete_vs_continuous_curves.pdf",
        png=report(
            "results/figures/fig3_7_discrete_vs_continuous_curves.png",
            caption="../report/fig3_7_discrete_vs_continuous_curves.rst",
            category="Figures",
            subcategory="Chapter 3",
        ),
        data="results/figures/fig3_7_discrete_vs_continuous_curves.csv",
    log:
        "results/logs/render_figure/fig3_7_discrete_vs_continuous_curves.log",
    params:
        module="discrete_vs_continuous_curves",
    script:
        "../scripts/render_figure.py"


rule render_fig3_8_normalized_peaks_by_scheme:
    input:
        metrics="results/metrics/continuous_vs_discrete.csv",
    output:
        pdf="results/figures/fig3_8_normalized_peaks_by_scheme.pdf",
        png=report(
            "results/figures/fig3_8_normalized_peaks_by_scheme.png",
            caption="../report/fig3_8_normalized_peaks_by_scheme.rst",
            category="Figures",
            subcategory="Chapter 3",
        ),
        data="results/figures/fig3_8_normalized_peaks_by_scheme.csv",
    log:
        "results/logs/render_figure/fig3_8_normalized_peaks_by_scheme.log",
    params:
        module="normalized_peaks_by_scheme",
    script:
        "../scripts/render_figure.py"


rule render_fig3_9_ankle_phase_portrait:
    input:
        portrait="results/portrait/continuous_vs_discrete.csv",
        lyapunov="results/lyapunov/continuous_vs_discrete.csv",
    output:
        pdf="results/figures/fig3_9_ankle_phase_portrait.pdf",
        png=report(
            "results/figures/fig3_9_ankle_phase_portrait.png",
            caption="../report/fig3_9_ankle_phase_portrait.rst",
            category="Figures",
            subcategory="Chapter 3",
        ),
        data="results/figures/fig3_9_ankle_phase_portrait.csv",
    log:
        "results/logs/render_figure/fig3_9_ankle_phase_portrait.log",
    params:
        module="ankle_phase_portrait",
    script:
        "../scripts/render_figure.py"


rule render_fig4_2_slope_basis_and_weights:
    output:
        pdf="results/figures/fig4_2_slope_basis_and_weights.pdf",
        png=report(
            "results/figures/fig4_2_slope_basis_and_weights.png",
            caption="../report/fig4_2_slope_basis_and_weights.rst",
            category="Figures",
            subcategory="Chapter 4",
        ),
        data="results/figures/fig4_2_slope_basis_and_weights.csv",
    log:
        "results/logs/render_figure/fig4_2_slope_basis_and_weights.log",
    params:
        module="slope_basis_and_weights",
    script:
        "../scripts/render_figure.py"


rule render_fig4_5_level_walking_speeds:
    input:
        curves="results/curves/slopes.csv",
        metrics="results/metrics/slopes.csv",
    output:
        pdf="results/figures/fig4_5_level_walking_speeds.pdf",
        png=report(
            "results/figures/fig4_5_level_walking_speeds.png",
            caption="../report/fig4_5_level_walking_speeds.rst",
            category="Figures",
            subcategory="Chapter 4",
        ),
        data="results/figures/fig4_5_level_walking_speeds.csv",
    log:
        "results/logs/render_figure/fig4_5_level_walking_speeds.log",
    params:
        module="level_walking_speeds",
    script:
        "../scripts/render_figure.py"


rule render_fig4_6_amputee_slopes:
    input:
        curves="results/curves/slopes.csv",
        metrics="results/metrics/slopes.csv",
    output:
        pdf="results/figures/fig4_6_amputee_slopes.pdf",
        png=report(
            "results/figures/fig4_6_amputee_slopes.png",
            caption="../report/fig4_6_amputee_slopes.rst",
            category="Figures",
            subcategory="Chapter 4",
        ),
        data="results/figures/fig4_6_amputee_slopes.csv",
    log:
        "results/logs/render_figure/fig4_6_amputee_slopes.log",
    params:
        module="amputee_slopes",
    script:
        "../scripts/render_figure.py"


rule render_fig4_7_able_bodied_slopes:
    input:
        curves="results/curves/slopes.csv",
        metrics="results/metrics/slopes.csv",
    output:
        pdf="results/figures/fig4_7_able_bodied_slopes.pdf",
        png=report(
            "results/figures/fig4_7_able_bodied_slopes.png",
            caption="../report/fig4_7_able_bodied_slopes.rst",
            category="Figures",
            subcategory="Chapter 4",
        ),
        data="results/figures/fig4_7_able_bodied_slopes.csv",
    log:
        "results/logs/render_figure/fig4_7_able_bodied_slopes.log",
    params:
        module="able_bodied_slopes",
    script:
        "../scripts/render_figure.py"


rule render_fig4_8_peak_push_off_power_by_slope:
    input:
        metrics="results/metrics/slopes.csv",
    output:
        pdf="results/figures/fig4_8_peak_push_off_power_by_slope.pdf",
        png=report(
            "results/figures/fig4_8_peak_push_off_power_by_slope.png",
            caption="../report/fig4_8_peak_push_off_power_by_slope.rst",
            category="Figures",
            subcategory="Chapter 4",
        ),
        data="results/figures/fig4_8_peak_push_off_power_by_slope.csv",
    log:
        "results/logs/render_figure/fig4_8_peak_push_off_power_by_slope.log",
    params:
        module="peak_push_off_power_by_slope",
    script:
        "../scripts/render_figure.py"


rule render_fig5_8_brace_forces_and_migration:
    input:
        metrics="results/metrics/brace.csv",
        posthoc_migration_norm="results/stats/brace/migration_norm.posthoc.csv",
        posthoc_force_top_norm="results/stats/brace/force_top_norm.posthoc.csv",
        posthoc_force_bottom_norm="results/stats/brace/force_bottom_norm.posthoc.csv",
    output:
        pdf="results/figures/fig5_8_brace_forces_and_migration.pdf",
        png=report(
            "results/figures/fig5_8_brace_forces_and_migration.png",
            caption="../report/fig5_8_brace_forces_and_migration.rst",
            category="Figures",
            subcategory="Chapter 5",
        ),
        data="results/figures/fig5_8_brace_forces_and_migration.csv",
    log:
        "results/logs/render_figure/fig5_8_brace_forces_and_migration.log",
    params:
        module="brace_forces_and_migration",
    script:
        "../scripts/render_figure.py"


rule render_figA_2_joint_parameters_across_slopes:
    output:
        pdf="results/figures/figA_2_joint_parameters_across_slopes.pdf",
        png=report(
            "results/figures/figA_2_joint_parameters_across_slopes.png",
            caption="../report/figA_2_joint_parameters_across_slopes.rst",
            category="Figures",
            subcategory="Appendix",
        ),
        data="results/figures/figA_2_joint_parameters_across_slopes.csv",
    log:
        "results/logs/render_figure/figA_2_joint_parameters_across_slopes.log",
    params:
        module="joint_parameters_across_slopes",
    script:
        "../scripts/render_figure.py"
