<?xml version="1.0" encoding="UTF-8" ?>
<GENETIC-CONFIG-FILE>
	<GeneticVariables>
		<Generations>	7	</Generations>
		<PopulationSize>40</PopulationSize>
		<MaxNodeGrowth>200</MaxNodeGrowth>
		<GrowthLimitType>SIZE</GrowthLimitType>
		<Tour