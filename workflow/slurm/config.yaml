# A Snakemake 7 profile that submits each job of workflow/Snakefile with sbatch (docs/study.md):
#   snakemake -s workflow/Snakefile --config study=STUDY.json out=OUT --profile workflow/slurm
# Each job asks for the threads and memory the study file gives it. Snakemake learns that a job
# ended from the files its job script leaves, so this needs no Slurm accounting (sacct), which
# Snakemake's own --slurm executor does. Add your cluster's partition or account to `cluster`.
cluster: "sbatch --parsable --job-name=a4d-{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --output=.snakemake/slurm-%j.log"
cluster-cancel: scancel
jobs: 100
latency-wait: 30
printshellcmds: true
