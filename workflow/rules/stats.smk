# Per study and tested metric: Shapiro-Wilk, RM-ANOVA with sphericity, Fisher LSD.


rule compute_stats:
    input:
        "results/metrics/{study}.csv",
    output:
        json="results/stats/{study}/{metric}.json",
        anova=report(
            "results/stats/{study}/{metric}.csv",
            caption="../report/stats_table.rst",
            category="Statistics",
            subcategory="{study}",
            labels={"metric": "{metric}", "table": "RM-ANOVA"},
        ),
        posthoc=report(
            "results/stats/{study}/{metric}.posthoc.csv",
            caption="../report/stats_table.rst",
            category="Statistics",
            subcategory="{study}",
            labels={"metric": "{metric}", "table": "Fisher LSD"},
        ),
        shapiro=report(
            "results/stats/{study}/{metric}.shapiro.csv",
            caption="../report/stats_table.rst",
            category="Statistics",
            subcategory="{study}",
            labels={"metric": "{metric}", "table": "Shapiro-Wilk"},
        ),
    log:
        "results/logs/compute_stats/{study}/{metric}.log",
    params:
        what="Shapiro-Wilk per condition, one-way repeated-measures ANOVA with Mauchly's test and Greenhouse-Geisser / Huynh-Feldt corrections, and Fisher LSD post-hoc tests",
    script:
        "../scripts/compute_stats.py"
