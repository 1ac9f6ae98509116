# The first rule per subject: check the folder and every file against docs/raw-data.md.


rule validate_subject:
    input:
        subject_inputs,
    output:
        "results/validated/{subject}.txt",
    params:
        folder=subject_folder,
    log:
        "results/logs/validate_subject/{subject}.log",
    script:
        "../scripts/validate_subject.py"
