<?xml version="1.0" encoding="UTF-8" ?>
<CONFIG>
	<GeneticVariables>
		<Generations>	7	</Generations>
		<PopulationSize>40</PopulationSize>
		<MaxNodeGrowth>200</MaxNodeGrowth>
		<GrowthLimitType>SIZE</GrowthLimitType>
		<TournamentSize>3</TournamentSize>
		<CrossOverRate>0.9</CrossOverRate>
		<MutationRate>0.1</MutationRate>
	</GeneticVariables>
	<GeneticOperators>
		<BinaryOperators>
			<BinaryOperator>+</BinaryOperator>
			<BinaryOperator>*</BinaryOperator>
		</BinaryOperators>
		<UnaryOperators><UnaryOperator>ABS</UnaryOperator></UnaryOperators>
		<TernaryOperators><TernaryOperator>IFLZ</TernaryOperator></TernaryOperators>
	</GeneticOperators>
	<Physics><Gravity>-9.81</Gravity></Physics>
	<Other><MaxSimSteps>2500</MaxSimSteps></Other>
</CONFIG>
