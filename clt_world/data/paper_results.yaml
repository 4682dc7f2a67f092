# The paper's published results, as printed: McClurg, Wagner, Rajtmajer, "Construal Level
# Theory for Agent-based Planning" (section 5: Tables 2-4, the t-tests of section 5.3 and
# Figure 5). `clt report --compare-paper` sets our tables next to these.
#
# Units as the paper prints them: success rates in %, "Distance* (10^5)" = mean(distance_cm) /
# 1e4 over successful trials with its standard deviation, "Plan Time* (min.)" = cumulative
# planning minutes over successful trials. A starred column is over successful trials only.
# null: the paper prints "n/a".

# Table 2, in the paper's order (0)-(9). `task` is the truth.xlsx id_item a trial row carries;
# `paper_name` is how the paper prints it. survey_agreement: % of survey respondents who agreed
# on the item's best placement (the paper's survey; carried into our Table 2 as data).
tasks:
  - {task: diamond ore, paper_name: diamond ore,
     distance: [23.0, 16.7], survey_agreement: 36.36, success: 62.50}
  - {task: orange stained glass, paper_name: stained glass,
     distance: [20.7, 15.9], survey_agreement: 40.00, success: 82.50}
  - {task: cake, paper_name: cake,
     distance: [15.3, 16.3], survey_agreement: 72.73, success: 50.83}
  - {task: jungle fence gate, paper_name: jungle fence gate,
     distance: [10.7, 10.3], survey_agreement: 55.56, success: 92.50}
  - {task: dark oak boat, paper_name: boat,
     distance: [18.6, 14.1], survey_agreement: 40.00, success: 89.17}
  - {task: evoker spawn egg, paper_name: spawn egg,
     distance: [25.1, 19.8], survey_agreement: 50.00, success: 41.67}
  - {task: redstone ore, paper_name: redstone ore,
     distance: [17.7, 15.6], survey_agreement: 44.44, success: 79.17}
  - {task: oak sign, paper_name: sign,
     distance: [16.4, 13.3], survey_agreement: 44.44, success: 90.00}
  - {task: arrow of harming (instant damage ii), paper_name: tipped arrow,
     distance: [16.1, 14.7], survey_agreement: 38.46, success: 44.44}
  - {task: potion of regeneration (0:22 - regeneration ii), paper_name: lingering potion,
     distance: [14.3, 13.1], survey_agreement: 40.00, success: 39.66}

# Table 3 (map complexity: 6, 12 and 18 locations).
maps:
  - {map: low, distance: [12.3, 11.8], success: 72.61}
  - {map: medium, distance: [19.9, 15.1], success: 69.85}
  - {map: high, distance: [21.2, 17.5], success: 59.70}

# Table 4 (construal method). plan_time: [mean, sd] in minutes.
construals:
  - {construal: none, paper_name: none,
     plan_time: [0.00, 0.00], distance: [21.3, 17.1], success: 56.03}
  - {construal: direct, paper_name: direct retrieval,
     plan_time: null, distance: [16.6, 14.3], success: 70.93}
  - {construal: similarity, paper_name: similarity,
     plan_time: [3.63, 2.96], distance: [17.0, 15.0], success: 71.83}
  - {construal: clustering, paper_name: clustering,
     plan_time: [1.45, 1.95], distance: [16.1, 14.7], success: 70.77}

# Section 5.3: two-sample t-tests of trial success, printed as "t(377)=2.7355, p=0.01". The paper
# prints |t| (its first pair has the lower rate). Its df are not Welch-Satterthwaite df: all six
# equal n_a + n_b - 2 for one set of group sizes (none 167, direct 212, similarity 214,
# clustering 211), close to each method's count of successful trials (300 x its rate). Nor are
# its t Welch's t of 0/1 success at Table 4's rates (direct vs similarity would be 0.21 over those
# sizes, 0.24 over 300 trials each).
ttests:
  - {a: none, b: direct, t: 2.7355, df: 377, p: 0.01}
  - {a: none, b: similarity, t: 2.0995, df: 379, p: 0.04}
  - {a: none, b: clustering, t: 2.8204, df: 376, p: 0.01}
  - {a: direct, b: similarity, t: 0.6510, df: 424, p: 0.52}
  - {a: direct, b: clustering, t: 0.1145, df: 421, p: 0.91}
  - {a: similarity, b: clustering, t: 0.7591, df: 423, p: 0.45}

# Figure 5: success rate (%) per map complexity and construal, read off the bar labels. The
# text's drops from the low to the high map (-18.5, -14.8, -11.8, -6.7 points) follow from them.
figure5:
  none: {low: 64.0, medium: 58.6, high: 45.5}
  direct: {low: 76.8, medium: 74.0, high: 62.0}
  similarity: {low: 76.8, medium: 73.7, high: 65.0}
  clustering: {low: 73.0, medium: 73.0, high: 66.3}
